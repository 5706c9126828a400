"""The server's safe defaults for a classroom (.streamlit/config.toml) and the pins."""

import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def config() -> dict:
    return tomllib.loads((ROOT / ".streamlit" / "config.toml").read_text())


def test_safe_server_defaults():
    c = config()
    assert c["server"]["enableXsrfProtection"] is True
    assert c["server"]["enableCORS"] is True  # CORS protection on: no other origins
    assert c["server"]["maxUploadSize"] <= 1  # the app takes no uploads
    assert c["client"]["showErrorDetails"] == "none"  # no tracebacks to the browser
    assert c["browser"]["gatherUsageStats"] is False
    assert c["server"]["headless"] is True


def test_light_and_dark_themes_are_defined():
    theme = config()["theme"]
    for mode in ("light", "dark"):
        assert {"primaryColor", "backgroundColor", "textColor"} <= set(theme[mode])


def test_the_app_requirements_are_exact_pins():
    lines = [
        line.strip()
        for line in (ROOT / "requirements.txt").read_text().splitlines()
        if line.strip() and not line.startswith("#")
    ]
    assert lines
    for line in lines:
        _, sep, version = line.partition("==")
        assert sep and version, f"not an exact pin: {line}"
    names = {line.split("==")[0] for line in lines}
    assert {"streamlit", "plotly", "numpy", "scipy", "pandas"} <= names
