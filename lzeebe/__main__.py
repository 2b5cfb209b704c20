from lzeebe.cli import main

main()
