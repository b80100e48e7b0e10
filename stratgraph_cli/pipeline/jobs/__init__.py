"""The jobs the commands run: one module per command family, above the parts that do them.

The rest of :mod:`stratgraph_cli.pipeline` lies below planning and verification (they
take its :class:`~stratgraph_cli.pipeline.Task`); these modules sit on top of them, so
that the commands (``stratgraph_cli.cli``) import only the pipeline, ``formats``,
``diagnostics`` and ``errors`` (docs/architecture.md). Each module is imported by the
command that needs it, so ``stratgraph --help`` loads none of the heavy parts:

- :mod:`.plan`: a task planned with the judge as the planner's gate (``plan``, ``simulate``);
- :mod:`.verify`: a trajectory file or a recording judged (``verify``);
- :mod:`.bench`: benchmark sittings and library CI (``bench``, ``ci``);
- :mod:`.learn`: strategies learned from recordings (``learn``);
- :mod:`.simulate`: executions in MuJoCo (``simulate``);
- :mod:`.lsp`: the language server (``lsp``).
"""
