from stratgraph_cli.cli.commands import run

run()
