"""The organisation browser shows every table of chapter 3 and appendices B-D from the spec."""

import re

import pytest

from webapp.society.spec import load_society

PAGES = [
    "/society",
    "/society/roles",
    "/society/groups",
    "/society/dependencies",
    "/society/scenes",
    "/society/norm-library",
    "/society/norm-analysis",
    "/society/ontology",
    "/society/parameters",
    "/society/verification",
]


@pytest.mark.parametrize("path", PAGES)
@pytest.mark.parametrize("rule_set", ["thesis", "spl-2014", "spl-2023"])
def test_every_page_renders(client, path, rule_set):
    r = client.get(f"{path}?rule_set={rule_set}")
    assert r.status_code == 200 and "<html" in r.text and f'?rule_set={rule_set}" aria-current' in r.text


def test_each_role_as_an_appendix_b_table_semi_formal_beside_formal(client):
    society = load_society()
    for rid, role in society.roles.items():
        page = client.get(f"/society/roles/{rid}").text
        assert f"Table {role.table}" in page
        cells = re.findall(r'<td class="formal">(.*?)</td>', page, re.S)
        assert len(cells) >= len(role.norms) + len(role.rights)
    page = client.get("/society/roles/h-tm").text
    assert "F<sub>h-tm</sub>(communicate(h-tm, b, {wireless, acoustic, visual}))" in page
    assert "PROHIBITED(h-tm, communicate(h-tm, b, {wireless, acoustic, visual}))" in page


def test_each_scene_with_its_pattern_drawn(client):
    society = load_society()
    for sid, scene in society.scenes.items():
        page = client.get(f"/society/scenes/{sid}").text
        if scene.pattern:
            assert page.count('class="landmark"') == len(scene.landmarks) + 2  # plus λS and λE
        else:
            assert "no script" in page


def test_the_dependency_graph_is_an_svg_of_the_roles(client):
    page = client.get("/society/dependencies").text
    assert page.count('class="node"') == 8 and 'data-type="network"' in page and 'data-type="market"' in page


def test_verification_links_each_finding_to_its_source(client):
    page = client.get("/society/verification").text
    assert 'href="/society/roles/a-ref?rule_set=thesis">a-ref.norms[3]' in page
    assert 'href="/society/scenes/block-player?rule_set=thesis">block-player' in page
    assert "Admitted: 3.5.1" in page


def test_unknown_role_scene_and_rule_set_are_404_pages(client):
    for path in ("/society/roles/mascot", "/society/scenes/party", "/society?rule_set=spl-1999"):
        r = client.get(path)
        assert r.status_code == 404 and "<html" in r.text


def test_parameters_page_marks_what_a_rule_set_overrides(client):
    page = client.get("/society/parameters?rule_set=spl-2014").text
    assert re.search(r'<tr class="created"><td><code>\$msgMaxBytes</code></td><td>40 bytes</td>', page)


def test_a_derived_rule_set_lists_what_it_took_out_and_why(client):
    page = client.get("/society?rule_set=spl-2023").text
    section = page[page.index('id="departures"') :]
    assert "Differences from thesis" in section and "role <code>coach</code>" in section and "2018" in section
    assert "formations[offensive].contracts.b6" in section  # what went with the coach
    assert "<code>$incrementBallHolding</code></td><td>(new)</td><td>10 s</td>" in section
    assert "config/champions_cup/params.yaml: penalties.ballHolding.incremental ? penaltyDurationIncrement" in section
    shield = client.get("/society?rule_set=spl-2023-shield").text
    shield = shield[shield.index('id="departures"') :]
    assert "Differences from spl-2023" in shield
    assert "<code>$playersPerTeam</code></td><td>7 count</td><td>5 count</td>" in shield
    assert "<code>$penaltyAreaLength</code></td><td>600 mm</td><td>1650 mm</td>" in section
    assert "verification page" in section
    assert 'id="departures"' not in client.get("/society?rule_set=thesis").text


def test_an_hsl_rule_set_s_page_says_what_the_hsl_changes(client):
    """The HSL's divisions: the page says there is no coach robot, cautions and the sending-off, play stopped, the
    division's team size, each from the HSL GameController's params.yaml."""
    page = client.get("/society?rule_set=hsl-2026-middle-advanced").text
    assert "HSL 2026, Middle division, Advanced" in page and "no coach robot" in page and "cautions" in page
    section = page[page.index('id="departures"') :]
    assert "Differences from spl-2023" in section
    assert "parameter <code>kickInDuration</code>" in section and "throw-in" in section
    assert "The HSL GameController&#39;s game" in section or "The HSL GameController's game" in section
    assert "config/middle_advanced/params.yaml: setPlays.throwIn.duration" in section
    small = client.get("/society?rule_set=hsl-2026-small-foundation").text
    small = small[small.index('id="departures"') :]
    assert "Differences from hsl-2026-middle-advanced" in small
    assert "<code>$playersPerTeam</code></td><td>5 count</td><td>4 count</td>" in small
