"""MkDocs hooks: the pages that live elsewhere in the repository or are generated join the site
at build time, so that nothing is copied by hand.

- reference/scene.md, reference/study.md: the key reference, from the schemas (docs/keys.py);
- validation.md and validation/<case>.md: validation/README.md and each case's README.md;
- performance.md: bench/README.md; config.md: config/README.md.
"""

import re
import sys
from pathlib import Path

from mkdocs.structure.files import File

sys.path.insert(0, str(Path(__file__).resolve().parent))
import keys  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def _validation_index(text: str) -> str:
    text = re.sub(r"\]\((\w+)/README\.md\)", r"](validation/\1.md)", text)
    return text.replace("](../docs/", "](")


def _case(text: str) -> str:
    return text.replace("](../../docs/", "](../")


def on_files(files, config):
    pages = {
        "reference/scene.md": keys.page("scene"),
        "reference/study.md": keys.page("study"),
        "validation.md": _validation_index((ROOT / "validation" / "README.md").read_text(encoding="utf-8")),
        "performance.md": (ROOT / "bench" / "README.md").read_text(encoding="utf-8"),
        "config.md": (ROOT / "config" / "README.md").read_text(encoding="utf-8"),
    }
    for case in sorted((ROOT / "validation").glob("*/README.md")):
        pages[f"validation/{case.parent.name}.md"] = _case(case.read_text(encoding="utf-8"))
    for uri, text in pages.items():
        files.append(File.generated(config, uri, content=text))
    return files
