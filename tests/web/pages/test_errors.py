"""Page routes answer people: HTML error pages in the layout with the reason, messages where an htmx action was
taken, a login page that says why, and a favicon."""


def test_bad_page_urls_answer_html_pages_with_the_reason(client, match):
    r = client.get("/matches/abc")
    assert r.status_code == 422 and "<html" in r.text and "Not accepted" in r.text and "match_id" in r.text
    r = client.get(f"/matches/{match['id']}/monitor?t=abc")
    assert (
        r.status_code == 422 and "<html" in r.text and "<strong>t</strong>" in r.text and "must be a number" in r.text
    )
    r = client.get("/no/such/page")
    assert r.status_code == 404 and "<html" in r.text and "There is no page /no/such/page" in r.text
    api = client.get("/api/matches/abc")
    assert api.status_code == 422 and api.headers["content-type"].startswith("application/json")
    assert client.get("/api/no/such").json() == {"detail": "Not Found"}


def test_an_htmx_refusal_is_shown_in_the_pages_alert_region(client, match, htmx_headers):
    r = client.get("/matches/999999/monitor", headers=htmx_headers)
    assert r.status_code == 404 and r.headers["HX-Retarget"] == "#flash" and 'role="alert"' in r.text
    assert "there is no match 999999" in r.text.lower()
    page = client.get(f"/matches/{match['id']}").text
    assert 'id="flash"' in page  # every page has the region


def test_the_login_page_says_why_the_visitor_was_sent_there(app):
    from fastapi.testclient import TestClient

    with TestClient(app) as anonymous:
        r = anonymous.get("/matches", follow_redirects=False)
        assert r.status_code == 303 and "why=login" in r.headers["location"]
        page = anonymous.get(r.headers["location"]).text
        assert 'id="login-reason"' in page and "/matches is for signed-in users" in page
        anonymous.cookies.set("touchline_session", "stale")
        r = anonymous.get("/matches/1/monitor", follow_redirects=False)
        assert "why=expired" in r.headers["location"]
        assert "Your session has ended" in anonymous.get(r.headers["location"]).text


def test_a_favicon(client):
    r = client.get("/favicon.ico")
    assert r.status_code == 200 and r.headers["content-type"] == "image/svg+xml" and r.content.startswith(b"<svg")
