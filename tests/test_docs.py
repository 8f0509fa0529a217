"""The docs' CLI page renders every command's help as Markdown (mkdocs-click, strict build)."""

import re

from panelflutter.cli import cli


def test_help_texts_hold_no_markdown_reference_links():
    # "[m] [default: x]" is a reference-style link to an undefined target for Markdown, which
    # the strict docs build rejects: write "in m [default: x]" instead
    for name, cmd in cli.commands.items():
        for p in cmd.params:
            text = getattr(p, "help", None) or ""
            assert not re.search(r"\]\s?\[", text), f"{name} {p.name}: {text!r}"
