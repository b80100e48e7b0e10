# generated problem cone-1135 on ur5-barrett (stratgraph_cli.bench.generate)
robot: ur5-barrett
start: {shoulder_pan_joint: 3.694651, shoulder_lift_joint: 3.652239, elbow_joint: -1.985756, wrist_1_joint: 0.196658, wrist_2_joint: 5.534024, wrist_3_joint: -1.777489, G1_f1_spread: 0.000000, G1_f1_prox: 0.300000, G1_f2_prox: 0.300000, G1_f3_prox: 0.300000}
obstacles:
  - {name: box5, shape: box, size: [0.0432, 0.0479, 0.0345], pose: {xyz: [0.5034, 0.2120, 0.2766], rpy: [0.0, 0.0, 1.7397]}}
  - {name: shelf6, shape: box, size: [0.2248, 0.3702, 0.0200], pose: {xyz: [0.7497, -0.1405, 0.3574], rpy: [0.0, 0.0, 1.7397]}}
