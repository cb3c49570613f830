"""``python -m ltlcomm.problem --schema`` prints the JSON Schema of the problem file."""

import sys

from ltlcomm.problem.schema import schema_json

if sys.argv[1:] == ["--schema"]:
    sys.stdout.write(schema_json())
else:
    sys.exit("usage: python -m ltlcomm.problem --schema  (prints the JSON Schema)")
