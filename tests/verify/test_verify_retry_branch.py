"""A conditional arc back to an earlier node (Fig. 1's retry: from `lifted` back to
`ready`) is a branch that passes its own source again: the judge's branch problem leaves
from a start of its own and stays acyclic."""

from __future__ import annotations

from stratgraph_cli import resources
from stratgraph_cli.pipeline import Strategy
from stratgraph_cli.verify.branches import branch_tdcsp, leaving_node


def test_a_retry_branch_leaves_from_its_own_start_and_passes_the_source_later():
    graph = Strategy.load(resources.strategies_dir() / "fig1_example.sg", "PickAndPlace").graph
    (retry,) = graph.conditional_arcs
    assert (retry.source, retry.target) == ("lifted", "ready")
    assert leaving_node(graph, "lifted", "ready") == "lifted.branch"
    tdcsp = branch_tdcsp(graph, "lifted", "ready")  # raised "cycle of arcs" before
    assert tdcsp.variables[0] == "lifted.branch"  # the start, before everything
    order = list(tdcsp.variables)
    assert order.index("ready") < order.index("reached") < order.index("grasped") < order.index("lifted") \
        < order.index("t")


def test_a_branch_forward_leaves_from_its_source():
    graph = Strategy.load(resources.strategies_dir() / "force_grasp.sg", "ForceGrasp").graph
    (contact,) = graph.conditional_arcs
    assert leaving_node(graph, contact.source, contact.target) == contact.source
