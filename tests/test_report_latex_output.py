"""report/render.py compile_pdf reads TeX's terminal output, which is not UTF-8: an
overfull line is echoed in the font's encoding (T1 ü is the byte 0xfc). A strict decode
made a night's report crash on a flagged Müller row (nightly-power, 2026-12-25)."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from report.render import compile_pdf, latex_available

TEX = r"""\documentclass{article}
\usepackage[utf8]{inputenc}
\IfFileExists{lmodern.sty}{\usepackage[T1]{fontenc}\usepackage{lmodern}}{\usepackage[T1]{fontenc}}
\begin{document}
\hbox to 1cm{Müller Müller Müller Müller}
\end{document}
"""


@pytest.mark.integration  # a real pdflatex
@pytest.mark.skipif(latex_available() is None, reason="no pdflatex (Debian texlive-latex-recommended; make setup)")
def test_an_overfull_line_in_t1_does_not_stop_the_pdf(tmp_path: Path) -> None:
    tex = tmp_path / "report.tex"
    tex.write_text(TEX)
    raw = subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "-jobname", "probe", tex.name],
                         cwd=tmp_path, capture_output=True, check=False).stdout
    with pytest.raises(UnicodeDecodeError):  # the output this test is about: not UTF-8
        raw.decode("utf-8")
    pdf, message = compile_pdf(tex)
    assert pdf is not None and pdf.is_file(), message
