#!/usr/bin/python3
"""docs/host-inputs.md carries the field table exactly as `dss input-fields` prints it.
usage: check_fields_doc.py DSS DOC"""
import subprocess
import sys

table = subprocess.run([sys.argv[1], "input-fields"], capture_output=True, check=True).stdout.decode()
doc = open(sys.argv[2]).read()
begin, end = "<!-- begin dss input-fields -->\n", "<!-- end dss input-fields -->"
copy = doc[doc.index(begin) + len(begin):doc.index(end)]
if copy != table:
    print("FAIL docs/host-inputs.md's field table differs from `dss input-fields`; regenerate it")
    sys.exit(1)
print("PASS the field table of docs/host-inputs.md is the code's")
