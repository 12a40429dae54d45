"""/docs (Swagger UI) and /redoc work offline: every asset they name is served by the service."""

import re

import pytest
from fastapi.testclient import TestClient

#: An absolute URL (scheme://host) or a protocol-relative one (//host).
EXTERNAL = re.compile(r"[a-z][a-z0-9+.-]*://|[\"'(]//", re.I)


@pytest.mark.parametrize("page", ["/docs", "/redoc"])
def test_docs_pages_name_no_other_host(client: TestClient, page: str) -> None:
    r = client.get(page)
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/html")
    html = r.text
    assert not EXTERNAL.search(html), EXTERNAL.search(html)
    assets = re.findall(r'(?:src|href)="([^"]+)"', html)
    assert any(a.endswith(".js") for a in assets), assets
    for asset in assets:
        got = client.get(asset)
        assert got.status_code == 200 and len(got.content) > 1000, asset
    spec = re.search(r"""(?:url: |spec-url=)["']([^"']+)["']""", html)
    assert spec is not None and client.get(spec.group(1)).json()["openapi"].startswith("3.")


def test_swagger_ui_is_version_5_and_has_its_styles(client: TestClient) -> None:
    """Swagger UI 4 cannot render the OpenAPI 3.1 that FastAPI writes; 5 can."""
    html = client.get("/docs").text
    (js,) = re.findall(r'src="([^"]+swagger-ui-bundle\.js)"', html)
    (css,) = re.findall(r'href="([^"]+swagger-ui\.css)"', html)
    assert re.search(rb'PACKAGE_VERSION:"5\.\d+\.\d+"', client.get(js).content)
    assert client.get(css).headers["content-type"].startswith("text/css")
    assert '"validatorUrl": null' in html  # no badge fetched from the validator's host
    assert client.get("/docs/oauth2-redirect").status_code == 200
