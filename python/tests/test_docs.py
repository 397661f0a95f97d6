"""The documentation under docs/ stays true: the configuration reference is the output of `dcmwalk config
--markdown` (generated from the config schema), and the Python API's example runs as written."""
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"


def test_configuration_reference_equals_the_generated_markdown():
    p = subprocess.run([sys.executable, "-m", "dcmwalk.cli", "config", "--markdown"], capture_output=True,
                       text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    committed = (DOCS / "configuration.md").read_text()
    assert committed == p.stdout, ("docs/configuration.md is stale: regenerate it with "
                                   "`.venv/bin/dcmwalk config --markdown > docs/configuration.md`")


def test_configuration_reference_lists_every_schema_field_once():
    from dcmwalk import cli
    text = (DOCS / "configuration.md").read_text()
    keys, sec = [], None
    for line in text.splitlines():
        m = re.match(r"^## `([^`]+)`", line)
        if m:
            sec = m.group(1)
        m = re.match(r"^\| `([^`]+)` \|", line)
        if m:
            keys.append(m.group(1) if m.group(1) == sec else f"{sec}.{m.group(1)}")
    assert keys == list(cli.config_fields())


def python_example():
    text = (DOCS / "python-api.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert len(blocks) == 1, "docs/python-api.md should hold exactly one ```python block, the runnable example"
    return blocks[0]


def test_python_api_example_walks_without_falling(tmp_path):
    script = tmp_path / "example.py"
    script.write_text(python_example())
    p = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert p.returncode == 0, p.stdout + p.stderr
    m = re.search(r"walked (-?[0-9.]+) m .*fell: (\w+)", p.stdout)
    assert m, p.stdout
    assert m.group(2) == "False"
    assert float(m.group(1)) > 0.3, p.stdout  # 2 s at 0.2 m/s commanded


def test_docs_link_only_to_files_that_exist():
    for doc in list(DOCS.glob("*.md")) + [ROOT / "README.md"]:
        for target in re.findall(r"\]\(([^)#:]+)(?:#[^)]*)?\)", doc.read_text()):
            assert (doc.parent / target).exists(), f"{doc.name}: link to {target}, which does not exist"
