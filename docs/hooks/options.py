"""MkDocs hook: the option tables of the tutorials come from the code, so docs and code cannot drift.

Two markers are replaced in every page before it is rendered:

``<!-- options: crease.scenarios.furrow.config:FurrowConfig -->``
    the parameters declared in that config dataclass, as ``crease.params.table`` writes them (the
    fields that are not command-line options, ``param(..., cli=False)``, left out);
``<!-- command-options: furrow -->``, ``<!-- command-options: analyze shadowgraph -->``
    the options of that ``crease`` command, read from the command itself (for ``furrow`` and
    ``fold`` those that are not fields of their config: ``--out``, ``--force``, ``--threads``, ...).

An unknown class or command fails the build.

Some docstrings are written in reStructuredText, which the API reference (Markdown) does not read; the
rendered pages get their math roles and directives (``:math:`x```, ``.. math::``) as math and their
cross-reference roles (``:mod:`x```, ``:func:`x```, ...) as code.
"""

from __future__ import annotations

import importlib
import re
import sys
from pathlib import Path

from mkdocs.exceptions import PluginError

OPTIONS = re.compile(r"<!--\s*options:\s*([\w.]+):(\w+)\s*-->")
COMMAND = re.compile(r"<!--\s*command-options:\s*([\w ]+?)\s*-->")
RST_MATH = re.compile(r":math:<code>(.*?)</code>", re.S)
RST_MATH_BLOCK = re.compile(r"<p>\.\. math::\s*(.*?)</p>", re.S)
RST_ROLE = re.compile(r":(?:mod|func|class|meth|attr|data|obj|exc):(<code>)")


def on_config(config, **kwargs):
    # the package is installed in .venv by `make docs`; a plain checkout works too
    src = str(Path(config.config_file_path).parent / "src")
    if src not in sys.path:
        sys.path.append(src)
    return config


def options_table(ref_module: str, ref_class: str) -> str:
    from crease import params

    try:
        cls = getattr(importlib.import_module(ref_module), ref_class)
    except (ImportError, AttributeError) as exc:
        raise PluginError(f"options marker: cannot load {ref_module}:{ref_class} ({exc})") from None
    hidden = {params.option_name(name, spec) for name, (spec, _, _) in params.specs(cls).items() if not spec.cli}
    rows = [row for row in params.table(cls).splitlines()
            if row.split("|")[1].strip().strip("`") not in hidden]
    return "\n".join(rows)


def command_table(path: str) -> str:
    import typer.main

    from crease import params
    import crease.cli

    cmd = typer.main.get_command(crease.cli.app)
    for name in path.split():
        try:
            cmd = cmd.commands[name]
        except (AttributeError, KeyError):
            raise PluginError(f"command-options marker: no command 'crease {path}'") from None
    config_options = set()  # a simulation command's config fields are in its options table
    if path in crease.cli.SCENARIOS:
        module, _, attr = crease.cli.SCENARIOS[path][0].partition(":")
        cls = getattr(importlib.import_module(module), attr)
        config_options = {params.option_name(n, spec) for n, (spec, _, _) in params.specs(cls).items() if spec.cli}
    rows = ["| option | meaning | default |", "|---|---|---|"]
    for p in cmd.params:
        if not getattr(p, "opts", None) or p.opts[0] in config_options or p.name == "help":
            continue
        if p.param_type_name == "argument":
            name = f"`{p.name.upper()}`"
        else:
            name = " / ".join(f"`{o}`" for o in [*p.opts, *p.secondary_opts])
        default = p.default if p.default is not None else ""
        if isinstance(default, bool) and p.secondary_opts:
            default = p.opts[0] if default else p.secondary_opts[0]
        elif isinstance(default, (list, tuple)):
            default = ", ".join(str(v) for v in default)
        if p.required:
            default = "required"
        cells = [str(getattr(p, "help", "") or ""), str(default)]
        rows.append(f"| {name} | " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
    return "\n".join(rows)


def on_page_markdown(markdown, page, config, files, **kwargs):
    markdown = OPTIONS.sub(lambda m: options_table(m.group(1), m.group(2)), markdown)
    return COMMAND.sub(lambda m: command_table(m.group(1)), markdown)


def on_page_content(html, page, config, files, **kwargs):
    if not page.file.src_uri.startswith("api/"):
        return html
    html = RST_MATH_BLOCK.sub(lambda m: f'<div class="arithmatex">\\[{m.group(1)}\\]</div>', html)
    html = RST_MATH.sub(lambda m: f'<span class="arithmatex">\\({m.group(1)}\\)</span>', html)
    return RST_ROLE.sub(r"\1", html)
