"""The documentation: every relative link, image and anchor resolves, every repository path quoted
in code exists, the README stays a landing page that links each reference page, and its Quick
start block is the two lines `.ci/run` reads."""

from __future__ import annotations

import argparse
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
README = ROOT / "README.md"
REFERENCE_PAGES = sorted((ROOT / "docs").glob("*.md")) + [ROOT / "shaders" / "README.md",
                                                           ROOT / "benchmarks" / "README.md"]
DOCS = [README, *REFERENCE_PAGES]
README_MAX_BYTES = 15_000

FENCE = re.compile(r"^```.*?^```", re.S | re.M)
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")  # [text](target) and ![alt](target)
CODE_SPAN = re.compile(r"`([^`\n]+)`")
HEADING = re.compile(r"^#{1,6}\s+(.*?)\s*#*$", re.M)
# A code span naming a file or folder of this repository, e.g. `tests/test_shaders.py`, `shaders/src/`.
REPO_PATH = re.compile(r"(?:pygl_lighting|shaders|tests|benchmarks|examples|demos|docs|scripts)/[\w./-]*")
# The same pattern `.ci/run` uses to find the Quick start block.
QUICK_START = re.compile(r"^#+\s*Quick start.*?^```sh\n(.*?)^```", re.S | re.M)


def prose(path: Path) -> str:
    """The page's text without its fenced code blocks (a link inside code is not a link)."""
    return FENCE.sub("", path.read_text(encoding="utf-8"))


def anchors(path: Path) -> set[str]:
    """The heading anchors GitHub generates: lower case, punctuation dropped, spaces to hyphens,
    a repeated heading numbered -1, -2, ..."""
    seen: dict[str, int] = {}
    for heading in HEADING.findall(prose(path)):
        slug = re.sub(r"[^\w\- ]", "", heading.replace("`", "").lower()).replace(" ", "-")
        count = seen.get(slug, 0)
        seen[slug] = count + 1
        if count:
            seen[f"{slug}-{count}"] = 1
    return set(seen)


def broken_links(path: Path) -> list[str]:
    """Each relative link or image of ``path`` whose file, or whose anchor, does not exist."""
    broken = []
    for target in LINK.findall(prose(path)):
        if re.match(r"[a-z]+:", target):  # https:, mailto: ... are not checked offline
            continue
        file_part, _, anchor = target.partition("#")
        linked = (path.parent / file_part).resolve() if file_part else path
        if not linked.exists():
            broken.append(f"{target}: no such file")
        elif anchor and (linked.suffix != ".md" or anchor not in anchors(linked)):
            broken.append(f"{target}: no such heading")
    return broken


@pytest.mark.parametrize("path", DOCS, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_every_link_and_image_resolves(path):
    assert broken_links(path) == []


@pytest.mark.parametrize("path", DOCS, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_every_quoted_repository_path_exists(path):
    """Paths in code spans are written from the repository root, whichever page quotes them."""
    quoted = {m.group(0) for span in CODE_SPAN.findall(path.read_text(encoding="utf-8"))
              for m in [REPO_PATH.fullmatch(span)] if m}
    assert sorted(p for p in quoted if not (ROOT / p).exists()) == []


def test_link_checker_reports_a_missing_file_and_a_missing_anchor(tmp_path):
    page = tmp_path / "page.md"
    (tmp_path / "other.md").write_text("# Other\n\n## A `code` heading\n")
    page.write_text("# Page\n\n[ok](other.md#a-code-heading) [self](#page) ![gone](gone.png) "
                    "[bad](other.md#nowhere)\n\n```\n[inside code](ignored.md)\n```\n")
    assert [line.split(":")[0] for line in broken_links(page)] == ["gone.png", "other.md#nowhere"]


def test_readme_links_every_reference_page():
    linked = {(README.parent / target.partition("#")[0]).resolve() for target in LINK.findall(prose(README))}
    assert [p.relative_to(ROOT).as_posix() for p in REFERENCE_PAGES if p not in linked] == []


def test_readme_is_a_landing_page():
    size = len(README.read_bytes())
    assert size < README_MAX_BYTES, f"README.md is {size} bytes; move reference material to docs/"


def test_quick_start_block_has_exactly_two_command_lines():
    """`.ci/run` executes line 2 of this block, and the README's text refers to lines 1 and 2."""
    block = QUICK_START.search(README.read_text(encoding="utf-8"))
    assert block, "README.md has no ```sh block under a 'Quick start' heading"
    lines = block.group(1).splitlines()
    assert len(lines) == 2 and all(line.strip() for line in lines), lines


SH_BLOCK = re.compile(r"^```sh\n(.*?)^```", re.S | re.M)
COMMAND_LINE = re.compile(r"^(?:\.venv/bin/)?pygl-lighting\s+([a-z][\w|-]*)(.*)$")
OPTION = re.compile(r"(?<![\w-])(--?[a-z][\w-]*)")


def documented_command_lines(path: Path) -> list[tuple[str, set[str]]]:
    """Each ``pygl-lighting COMMAND ...`` line of the page's sh blocks: (command, its options);
    ``render|check`` is a line of each."""
    lines = []
    for block in SH_BLOCK.findall(path.read_text(encoding="utf-8")):
        for line in block.splitlines():
            match = COMMAND_LINE.match(line.split("  #")[0].strip())
            if match:
                options = set(OPTION.findall(match.group(2)))
                lines += [(command, options) for command in match.group(1).split("|")]
    return lines


def cli_options() -> dict[str, list[tuple[str, ...]]]:
    """Every subcommand of ``pygl-lighting`` and its options (each option's strings, e.g.
    ``("-o", "--output")``), from the parser itself."""
    from pygl_lighting.cli import _parser

    (subparsers,) = [a for a in _parser()._actions if isinstance(a, argparse._SubParsersAction)]
    return {name: [tuple(a.option_strings) for a in parser._actions
                   if a.option_strings and not isinstance(a, argparse._HelpAction)]
            for name, parser in subparsers.choices.items()}


@pytest.mark.parametrize("path", DOCS, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_every_documented_command_line_names_real_commands_and_options(path):
    commands = {name: {s for strings in options for s in strings} for name, options in cli_options().items()}
    wrong = [f"{command} {sorted(options - commands.get(command, set()))}"
             for command, options in documented_command_lines(path)
             if command not in commands or options - commands[command]]
    assert wrong == []


def test_cli_page_documents_every_command_and_option():
    """docs/cli.md says it holds every command and option: each subcommand has a synopsis there,
    and its synopses together name every option the parser has (by one of its spellings)."""
    documented: dict[str, set[str]] = {}
    for command, options in documented_command_lines(ROOT / "docs" / "cli.md"):
        documented.setdefault(command, set()).update(options)
    missing = {command: [strings[-1] for strings in options if not documented.get(command, set()) & set(strings)]
               for command, options in cli_options().items()}
    assert {command: options for command, options in missing.items() if options or command not in documented} == {}


def test_command_line_checks_find_a_wrong_option_and_an_unknown_command(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("```sh\npygl-lighting render|check [SCENE] --sise WxH\npygl-lighting rendr -o X\n```\n")
    assert documented_command_lines(page) == [("render", {"--sise"}), ("check", {"--sise"}), ("rendr", {"-o"})]
    commands = cli_options()
    assert ("-o", "--output") in commands["render"] and "rendr" not in commands
    assert not [strings for strings in commands["render"] if "--sise" in strings]
