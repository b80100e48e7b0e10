"""Verification of trajectories and recordings against strategies (§VII eq. 3, §IX).

``verify_trajectory(trajectory, tdcsp, robot, scene, resolution)`` and
``verify_recording(recording, tdcsp, kb, robot, scene, resolution)`` return a
:class:`~stratgraph_cli.verify.report.Report`; see :mod:`stratgraph_cli.verify.verifier`.
"""

from stratgraph_cli.verify.assignment import AssignmentSearch, SearchResult, Unplaced
from stratgraph_cli.verify.branches import branch_tdcsp, verify_branches
from stratgraph_cli.verify.report import Issue, Report, render
from stratgraph_cli.verify.sampling import DEFAULT_RESOLUTION
from stratgraph_cli.verify.verifier import (JOINT_STATES_SUBJECT, JOINT_STATES_TOPIC, recording_metadata,
                                           verify_recording, verify_trajectory)

__all__ = [
    "DEFAULT_RESOLUTION", "JOINT_STATES_SUBJECT", "JOINT_STATES_TOPIC", "AssignmentSearch", "Issue", "Report",
    "SearchResult", "Unplaced", "branch_tdcsp",
    "recording_metadata", "render", "verify_branches", "verify_recording", "verify_trajectory",
]
