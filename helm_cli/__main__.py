"""`python -m helm_cli` runs the same command as the `helm-cli` script."""

from helm_cli.cli.main import main

if __name__ == "__main__":
    main()
