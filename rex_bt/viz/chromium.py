"""Headless Chromium screenshots of a page (the recording, or the live server's page).

Flags from the stack notes: SwiftShader WebGL via `--enable-unsafe-swiftshader` (never
`--use-gl=swiftshader`, which renders blank), no network chatter, a fresh profile each time.
`--virtual-time-budget` lets the page's animation run for that long before the shot.
"""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from pathlib import Path

CHROMIUM = "/usr/bin/chromium"
INSTALL_HINT = "apt-get update && apt-get install -y chromium"


def chromium_path() -> str | None:
    """The Chromium binary, or None when it is not installed."""
    if Path(CHROMIUM).exists():
        return CHROMIUM
    return shutil.which("chromium")


def screenshot(url: str, png: str | Path, *, width: int = 1280, height: int = 720,
               virtual_time_ms: int = 2000, timeout_s: float = 90.0) -> Path:
    """Render `url` headless and write the PNG; RuntimeError if Chromium fails or is missing."""
    binary = chromium_path()
    if binary is None:
        raise RuntimeError(f"Chromium is not installed; install it with: {INSTALL_HINT}")
    out = Path(png).resolve()
    out.unlink(missing_ok=True)
    with tempfile.TemporaryDirectory(prefix="rex-chromium-") as profile:
        cmd = [binary, "--headless", "--no-sandbox", "--disable-gpu",
               "--enable-unsafe-swiftshader", "--disable-background-networking",
               "--disable-component-update", "--disable-sync", "--no-first-run",
               "--hide-scrollbars", f"--user-data-dir={profile}", f"--screenshot={out}",
               f"--window-size={width},{height}", f"--virtual-time-budget={virtual_time_ms}",
               url]
        done = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s,
                              check=False)
    if not out.exists():
        raise RuntimeError(f"Chromium wrote no screenshot (exit {done.returncode}): "
                           f"{done.stderr.strip()[-500:]}")
    return out
