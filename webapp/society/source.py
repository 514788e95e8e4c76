"""Reading spec files with positions: every scalar remembers its file, line and column, so a mistake in a
norm's text is reported where it stands in the YAML file."""

from __future__ import annotations

from pathlib import Path

import yaml


class Located(str):
    """A string from a spec file, with where its text starts (1-based line and column)."""

    file: str
    line: int
    column: int
    style: str | None
    raw: str

    def position(self, line_in_text: int, column_in_text: int) -> tuple[int, int]:
        """Map a place inside the (folded) text back to the file."""
        offset = _offset(str(self), line_in_text, column_in_text)
        return _file_position(self, offset)


def _offset(text: str, line: int, column: int) -> int:
    lines = text.split("\n")
    return sum(len(x) + 1 for x in lines[: line - 1]) + column - 1


def _file_position(s: Located, offset: int) -> tuple[int, int]:
    # Walk the raw source of the scalar: a line break and the next line's indentation fold to one space.
    raw = s.raw
    i = 0
    line, col = s.line, s.column
    if s.style in ("'", '"'):
        i, col = 1, col + 1  # skip the opening quote
    elif s.style in ("|", ">"):
        nl = raw.find("\n")
        i = nl + 1
        line += 1
        indent = len(raw[i:]) - len(raw[i:].lstrip(" "))
        i += indent
        col = indent + 1
    consumed = 0
    while i < len(raw) and consumed < offset:
        if raw[i] == "\n":
            i += 1
            line += 1
            indent = len(raw[i:]) - len(raw[i:].lstrip(" "))
            i += indent
            col = indent + 1
        else:
            i += 1
            col += 1
        consumed += 1
    return line, col


class _Loader(yaml.SafeLoader):
    pass


def _construct_str(loader: _Loader, node: yaml.ScalarNode) -> Located:
    value = Located(loader.construct_scalar(node))
    value.file = loader.name
    value.line = node.start_mark.line + 1
    value.column = node.start_mark.column + 1
    value.style = node.style
    value.raw = (
        node.start_mark.buffer[node.start_mark.index : node.end_mark.index] if node.start_mark.buffer else str(value)
    )
    return value


_Loader.add_constructor("tag:yaml.org,2002:str", _construct_str)


def load_yaml(path: Path) -> dict:
    text = path.read_text(encoding="utf-8")
    loader = _Loader(text)
    loader.name = path.name
    try:
        data = loader.get_single_data()
    finally:
        loader.dispose()
    if not isinstance(data, dict):
        raise ValueError(f"{path.name}: a spec file holds a mapping at its top")
    return data
