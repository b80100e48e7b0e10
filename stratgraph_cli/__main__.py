from stratgraph_cli.cli.main import main

main()
