"""The key reference of a scene or a study, generated from its JSON schema (the only place a key,
its type, default and description are written): every key as a dotted path, `[]` for the items
of a list, `(type: box)` for keys that only a variant of an item has.

    python docs/keys.py scene|study      # print the markdown table
    python docs/keys.py --write          # refresh the study-key block of config/README.md
    python docs/keys.py --check          # exit 1 when that block is stale

The docs build (docs/hooks.py) renders docs/reference/*.md from here; nothing of it is written
by hand.
"""

import json
import sys
from importlib import resources
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
CONFIG_README = ROOT / "config" / "README.md"
BEGIN, END = "<!-- keys -->", "<!-- /keys -->"


def schema(name: str) -> dict:
    """The shipped schema `name` (scene or study)."""
    return yaml.safe_load(resources.files("sphcore.config").joinpath(f"schemas/{name}.schema.yaml").read_text(encoding="utf-8"))


def _resolve(node: dict, root: dict) -> dict:
    """node with its $ref merged in (the node's own keys win, as in the schema's intent)."""
    while isinstance(node, dict) and "$ref" in node:
        target = root
        for part in node["$ref"].lstrip("#/").split("/"):
            target = target[part]
        node = {**target, **{k: v for k, v in node.items() if k != "$ref"}}
    return node


def _type(node: dict) -> str:
    if "enum" in node:
        return " \\| ".join(f"`{json.dumps(v)}`" for v in node["enum"])
    if "const" in node:
        return f"`{json.dumps(node['const'])}`"
    t = node.get("type")
    if isinstance(t, list):
        return " or ".join(t)
    if t == "array" and isinstance(node.get("items"), dict) and node["items"].get("type") in ("number", "integer", "string"):
        return f"list of {node['items']['type']}"
    if t:
        return t
    alts = node.get("oneOf") or node.get("anyOf")
    return " or ".join(_type(a) or "object" for a in alts) if alts else ""


def _limits(node: dict) -> str:
    marks = {
        "minimum": ">=",
        "maximum": "<=",
        "exclusiveMinimum": ">",
        "exclusiveMaximum": "<",
        "minItems": "items >=",
        "maxItems": "items <=",
    }
    return ", ".join(f"{m} {node[k]}" for k, m in marks.items() if k in node)


def rows(node: dict, root: dict, path: str = "", note: str = ""):
    """(key, type, default, description) for node and everything under it."""
    node = _resolve(node, root)
    if path:
        default = f"`{json.dumps(node['default'])}`" if "default" in node else ""
        desc = " ".join(str(node.get("description", "")).split())
        lim = _limits(node)
        yield path + note, _type(node), default, desc + (f" ({lim})" if lim else "")
    for key, sub in (node.get("properties") or {}).items():
        if sub is True:
            continue
        yield from rows(sub, root, f"{path}.{key}" if path else key)
    if isinstance(node.get("items"), dict):
        yield from rows_below(node["items"], root, f"{path}[]")
    for alt in node.get("oneOf") or node.get("anyOf") or []:
        alt = _resolve(alt, root)
        if alt.get("properties"):
            yield from rows_below(alt, root, path)
    if isinstance(node.get("additionalProperties"), dict):
        yield from rows_below(node["additionalProperties"], root, f"{path}.NAME")


def rows_below(node: dict, root: dict, path: str):
    """rows of the keys under node (not node itself), variants of allOf if/then labelled."""
    node = _resolve(node, root)
    for key, sub in (node.get("properties") or {}).items():
        if sub is not True:
            yield from rows(sub, root, f"{path}.{key}")
    if isinstance(node.get("items"), dict):
        yield from rows_below(node["items"], root, f"{path}[]")
    for part in node.get("allOf") or []:
        cond = (part.get("if") or {}).get("properties") or {}
        label = ", ".join(f"{k}: {json.dumps(v.get('const', v.get('enum')))}" for k, v in cond.items())
        for key, sub in ((part.get("then") or {}).get("properties") or {}).items():
            if sub is not True:
                yield from rows(sub, root, f"{path}.{key}", f" ({label})" if label else "")
    for alt in node.get("oneOf") or node.get("anyOf") or []:
        yield from rows_below(alt, root, path)


def table(name: str) -> str:
    """The markdown table of every key of schema `name`, in the schema's order."""
    root = schema(name)
    out = ["| key | type | default | what |", "|---|---|---|---|"]
    seen = set()
    for key, typ, default, desc in rows(root, root):
        if (key, desc) in seen:
            continue
        seen.add((key, desc))
        out.append(f"| `{key}` | {typ} | {default} | {desc.replace('|', chr(92) + '|')} |")
    return "\n".join(out)


def page(name: str) -> str:
    """A reference page: the schema's title and description, then the table."""
    root = schema(name)
    intro = " ".join(str(root.get("description", "")).split())
    return (
        f"# {root.get('title', name)}: every key\n\n"
        f"Generated from `sphcore/config/schemas/{name}.schema.yaml`, the schema every {name} is validated "
        f"against (unknown keys are errors). {intro}\n\n{table(name)}\n"
    )


def config_readme() -> str:
    """config/README.md with its key block rendered from the study schema."""
    text = CONFIG_README.read_text(encoding="utf-8")
    head, rest = text.split(BEGIN, 1)
    return f"{head}{BEGIN}\n{table('study')}\n{END}{rest.split(END, 1)[1]}"


def main(argv):
    if argv in (["scene"], ["study"]):
        print(table(argv[0]))
        return 0
    if argv == ["--write"]:
        CONFIG_README.write_text(config_readme(), encoding="utf-8")
        return 0
    if argv == ["--check"]:
        stale = config_readme() != CONFIG_README.read_text(encoding="utf-8")
        if stale:
            print("config/README.md: its key table differs from the study schema (run python docs/keys.py --write)")
        return int(stale)
    print(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
