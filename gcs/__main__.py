"""`python -m gcs ...` == `formation gcs ...`."""

import argparse
import logging
import sys

from .cli import add_parser

parser = argparse.ArgumentParser(prog="python -m gcs")
add_parser(parser.add_subparsers(dest="command"))
logging.basicConfig(level=logging.INFO, format="%(asctime)s %(name)s %(levelname)s: %(message)s")
args = parser.parse_args(["gcs", *sys.argv[1:]])
from mission.jit import warm_up  # noqa: E402

warm_up()  # the kernels compiled or loaded before the first tick
sys.exit(args.func(args))
