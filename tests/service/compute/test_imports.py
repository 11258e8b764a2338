"""The compute package stays free of HTTP: importing it loads no web framework."""

from __future__ import annotations

import subprocess
import sys

MODULES = tuple(f"camberline.service.compute{name}"
                for name in ("", ".pool", ".channel", ".worker", ".task", ".surface"))


def test_no_http_library_is_imported() -> None:
    script = (f"import sys; import {', '.join(MODULES)}; "
              "print(sorted({name.split('.')[0] for name in sys.modules} "
              "& {'fastapi', 'starlette', 'pydantic', 'uvicorn', 'httpx'}))")
    run = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         check=True)
    assert run.stdout.strip() == "[]"
