"""Peer planners that stratgraph measures itself against (``stratgraph bench --peer``)."""
