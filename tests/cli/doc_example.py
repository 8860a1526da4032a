"""The worked example of docs/scenario.md, taken from the page itself, is a scenario that
`ctap check` accepts with a feasible start and target."""
import re
import subprocess
import sys
import tempfile

ctap, page = sys.argv[1], sys.argv[2]
text = open(page, encoding="utf-8").read()
m = re.search(r"## Worked example.*?```json\n(.*?)```", text, re.S)
assert m, f"{page}: no JSON block under '## Worked example'"
with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
    f.write(m.group(1))
r = subprocess.run([ctap, "check", f.name], capture_output=True, text=True)
print(r.stdout, r.stderr)
assert r.returncode == 0, f"ctap check exited {r.returncode}"
assert ": well-formed (" in r.stdout
assert "start " in r.stdout and "feasible (ok)" in r.stdout
assert re.search(r"target .*: feasible", r.stdout)
