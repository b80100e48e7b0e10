"""stratgraph: manipulation strategies as strategy graphs (Jäkel et al., KIT).

Data flow (see DESIGN.md): ``.sg`` text → syntax tree → StrategyGraph → TDCSP →
TDCSP-RRT plan → Trajectory → export / verify; demonstrations → learn → StrategyGraph.
"""

__version__ = "0.1.0"
