"""The tunable parameters of TDCSP-RRT and its post-processing (:class:`Options`; times in s)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass
class Options:
    """Tunable parameters of the search (times in s)."""

    step_time: float = 0.12  #: largest extension, as time at the velocity limits
    slowdown: float = 1.6  #: NextTime draws dt in [1, slowdown] × the motion's minimum time
    min_dt: float = 0.01  #: smallest time step of an extension
    constrained_sample: float = 0.5  #: probability of ConstrainedSample in RandomConfiguration
    ik_sample: float = 0.5  #: probability of IK for a position/orientation pair in ConstrainedSample
    #: Newton iterations a ConstrainedSample may spend projecting: the sample only gives
    #: the extension a direction (the extension projects its step again), and one that
    #: has not converged by then is used unprojected, as one whose projection fails
    sample_projection_iterations: int = 12
    goal_roots: int = 8  #: most roots of the backward tree (goal configurations) at first
    #: iterations after which one more root is allowed: with a fixed set of roots, a goal
    #: whose roots all lie in components the start cannot reach (another IK branch under
    #: an orientation constraint) is never found, however long the search runs
    root_every: int = 300
    new_root: float = 0.1  #: probability per iteration of sampling another goal root
    goal_near_tree: float = 0.5  #: probability that a goal root starts from a forward node's joints
    goal_retries: int = 4  #: re-projections of a goal sample in collision, each from a jittered copy
    goal_jitter: float = 0.15  #: standard deviation (rad) of that jitter
    goal_separation: bool = True  #: a goal projection in collision projected again with its pairs kept apart (planning/separation.py)
    #: a goal sample's projection gives up once its error stops falling (a goal set that
    #: Newton rarely reaches from a random sample: more samples instead of 40 iterations each)
    goal_stall: bool = True
    edge_resolution: float = 0.04  #: joint step (rad) between collision checks along a motion
    projection: str = "newton"  #: "newton" (Jacobian pseudo-inverse) or "rgd" (Stilman)
    goal_test_every: int = 1  #: forward single-tree goal test at most every this many candidates
    max_nodes: int = 20000  #: per tree
    #: after the shortcut, node times move as early as the temporal constraints allow,
    #: each phase moving at most this share of the velocity limits (0: keep the search's
    #: randomly slowed timing)
    speed_share: float = 0.8
    #: iterations a piece after the first may take (its searches together) before the
    #: previous piece is planned again, to end in another state (counted, not timed, so
    #: a seed gives the same plan on any machine)
    backtrack_iterations: int = 1500
    #: iterations after which a search that found nothing is begun afresh (new trees, the
    #: random stream going on), the budget doubling each time; None: never
    restart_iterations: int | None = 1000
