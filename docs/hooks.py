"""mkdocs hook: insert the case-file reference generated from the pydantic schema."""

from panelflutter.config import reference_markdown

MARKER = "<!-- config-reference -->"


def on_page_markdown(markdown, page, config, files):  # noqa: ARG001 - mkdocs hook signature
    if MARKER in markdown:
        return markdown.replace(MARKER, reference_markdown())
    return markdown
