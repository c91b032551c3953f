"""Render the report context to HTML (always) and to PDF through LaTeX (when present)."""

from __future__ import annotations

import re
import shutil
import subprocess
import unicodedata
from pathlib import Path
from typing import Any

import jinja2
from markupsafe import Markup, escape

from report.nobreak import pieces

TEMPLATES = Path(__file__).resolve().parent / "templates"
LATEX_TIMEOUT_S = 300

# Characters pdflatex (OT1 fonts, utf8 inputenc) cannot set directly.
TEX_UNICODE = {
    "±": r"$\pm$", "×": r"$\times$", "…": r"\ldots{}", "–": "--", "—": "---", "≤": r"$\le$", "≥": r"$\ge$",
    "°": r"$^\circ$", "²": r"$^2$", "³": r"$^3$", "µ": r"$\mu$", "μ": r"$\mu$", "ρ": r"$\rho$", "τ": r"$\tau$",
    "η": r"$\eta$", "ε": r"$\varepsilon$", "φ": r"$\phi$", "Δ": r"$\Delta$", "·": r"$\cdot$", "→": r"$\to$",
    "≈": r"$\approx$", "−": r"$-$", "’": "'", "‘": "`", "“": "``", "”": "''", "\u00a0": "~",
}
TEX_SPECIAL = {"\\": r"\textbackslash{}", "&": r"\&", "%": r"\%", "$": r"\$", "#": r"\#", "_": r"\_",
               "{": r"\{", "}": r"\}", "~": r"\textasciitilde{}", "^": r"\textasciicircum{}",
               "<": r"\textless{}", ">": r"\textgreater{}", "|": r"\textbar{}"}
# Latin letters with accents are fine with inputenc utf8 + OT1 (composed accents).
LATIN_OK = re.compile(r"[À-ÿ]")


def _tex_chars(text: str, breaks: bool) -> str:
    out: list[str] = []
    for i, ch in enumerate(text):
        if ch == "-" and text[i + 1:i + 2] == "-":  # an option such as --history, not an en dash
            out.append("-{}")
        elif ch in TEX_SPECIAL:
            out.append(TEX_SPECIAL[ch])
            if ch == "_" and breaks:
                out.append(r"\allowbreak{}")
        elif ch in TEX_UNICODE:
            out.append(TEX_UNICODE[ch])
        elif ord(ch) < 128:
            out.append(ch)
            if ch in "/.,;:=" and breaks:  # let long paths, hashes and lists break in narrow columns
                out.append(r"\allowbreak{}")
        elif LATIN_OK.match(ch):
            out.append(ch)
        else:
            plain = unicodedata.normalize("NFKD", ch).encode("ascii", "ignore").decode()
            out.append(plain or "?")
    return "".join(out)


def tex_escape(value: Any) -> str:
    """``value`` as LaTeX text; a number, run id, commit or date (with its unit) in an
    ``\\mbox``, so that no line breaks inside it (report/nobreak.py)."""
    return "".join(r"\mbox{" + _tex_chars(piece, False) + "}" if whole else _tex_chars(piece, True)
                   for piece, whole in pieces(str(value)))


def html_nobreak(value: Any) -> Markup:
    """``value`` HTML-escaped, each number, run id, commit or date (with its unit) in a
    ``<span class="nobr">`` (report/nobreak.py; the class is in report.css)."""
    return Markup("".join(f'<span class="nobr">{escape(piece)}</span>' if whole else str(escape(piece))
                          for piece, whole in pieces(str(value))))


def render_html(context: dict[str, Any], out_dir: Path) -> Path:
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(TEMPLATES), autoescape=True, undefined=jinja2.StrictUndefined,
        trim_blocks=False, lstrip_blocks=False,
    )
    env.filters["nobr"] = html_nobreak
    html = env.get_template("report.html.j2").render(**context, css=(TEMPLATES / "report.css").read_text())
    path = out_dir / "index.html"
    path.write_text(html)
    return path


def render_tex(context: dict[str, Any], out_dir: Path) -> Path:
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(TEMPLATES),
        block_start_string=r"\BLOCK{", block_end_string="}",
        variable_start_string=r"\VAR{", variable_end_string="}",
        comment_start_string=r"\#{", comment_end_string="}",
        line_comment_prefix="%#", trim_blocks=True, lstrip_blocks=True, autoescape=False,
        undefined=jinja2.StrictUndefined,
    )
    env.filters["tex"] = tex_escape
    path = out_dir / "report.tex"
    path.write_text(env.get_template("report.tex.j2").render(**context))
    return path


def latex_available() -> str | None:
    """The LaTeX driver to use ("latexmk" or "pdflatex"), or None."""
    for tool in ("latexmk", "pdflatex"):
        if shutil.which(tool):
            return tool
    return None


def compile_pdf(tex: Path) -> tuple[Path | None, str]:
    """report.tex -> report.pdf; returns (pdf or None, a message for the user)."""
    tool = latex_available()
    if tool is None:
        return None, "pdflatex is not installed (Debian texlive-latex-recommended): PDF skipped, HTML written"
    if tool == "latexmk":
        commands = [["latexmk", "-pdf", "-interaction=nonstopmode", "-halt-on-error", tex.name]]
    else:  # twice, for the table of contents and longtable widths
        commands = [["pdflatex", "-interaction=nonstopmode", "-halt-on-error", tex.name]] * 2
    for cmd in commands:
        try:
            # errors="replace": TeX echoes overfull lines in the font's encoding (T1 ü is byte 0xfc),
            # not UTF-8; a strict decode turned such a warning into a crash of the whole report
            proc = subprocess.run(cmd, cwd=tex.parent, capture_output=True, text=True, encoding="utf-8",
                                  errors="replace", timeout=LATEX_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            return None, f"{cmd[0]} took longer than {LATEX_TIMEOUT_S} s: PDF not written (see {tex.with_suffix('.log')})"
        if proc.returncode != 0:
            errors = [line for line in proc.stdout.splitlines() if line.startswith("!")][:3]
            return None, f"{cmd[0]} failed ({'; '.join(errors) or 'see log'}): see {tex.with_suffix('.log')}"
    pdf = tex.with_suffix(".pdf")
    return (pdf, f"wrote {pdf}") if pdf.is_file() else (None, f"{tool} ran but wrote no {pdf.name}")
