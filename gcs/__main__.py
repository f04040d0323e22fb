"""`python -m gcs ...` == `formation gcs ...`."""

import argparse
import logging
import sys

from .cli import add_parser

parser = argparse.ArgumentParser(prog="python -m gcs")
add_parser(parser.add_subparsers(dest="command"))
logging.basicConfig(level=logging.INFO, format="%(asctime)s %(name)s %(levelname)s: %(message)s")
args = parser.parse_args(["gcs", *sys.argv[1:]])
sys.exit(args.func(args))
