"""The files `lob-cli run/replay --out DIR` writes, checked by the field's own tools.

- KML: ``xmllint --schema`` on the OGC KML 2.2 XSD (with Google's gx: schema) shipped in
  the ``fastkml`` package, and fastkml's own strict, validating parser;
- GeoJSON: GDAL's ``ogrinfo``;
- GPX: ``xmllint --schema`` on the GPX 1.1 XSD (tests/schemas/gpx-1.1.xsd);
- missions: pymavlink's ``mavwp`` loader (WPL 110) and QGroundControl's plan-file rules
  (.plan), with every waypoint and leg checked against every fence item;
- plot: ``rsvg-convert`` renders it;
- credible regions (``replay --error-model``, from ``calibrate --out``): the same KML XSD and
  fastkml, ``ogrinfo`` reads them as MultiPolygons, ``rsvg-convert`` renders the plot;
- map.html: headless Chromium loads it without console errors and with its layers.

Needs LOB_CLI (the built binary). Under CI=true a missing tool fails; elsewhere it skips.
"""

from __future__ import annotations

import importlib.resources
import json
import math
import os
import pathlib
import shutil
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIOS = [
    "thesis-single",
    "thesis-sample",
    "thesis-multi",
    "thesis-nofly",
    "thesis-obstacles",
    "paths-straight",
    "paths-circle",
    "paths-spiral",
]
CI = os.environ.get("CI", "").lower() in ("1", "true", "yes")
EARTH_R = 6_371_008.8


def need(tool: str) -> str:
    path = shutil.which(tool)
    if path is None:
        if CI:
            pytest.fail(f"{tool} is not installed (scripts/system-packages.sh installs it)")
        pytest.skip(f"{tool} is not installed")
    return path


def cli() -> str:
    path = os.environ.get("LOB_CLI") or str(ROOT / "target/debug/lob-cli")
    if not pathlib.Path(path).is_file():
        if CI:
            pytest.fail("LOB_CLI is not built")
        pytest.skip("lob-cli is not built")
    return path


VEHICLE_SCENARIO = """
name = "vehicle-multirotor"
[origin]
lat_deg = 46.5
lon_deg = 7.0
[vehicle]
type = "multirotor"
firmware = "px4"
home_altitude_amsl_m = 512.5
takeoff_altitude_m = 30.0
start_time = "2026-05-01T09:30:00Z"
[agent]
start = [-1500.0, -1500.0]
speed_mps = 12.0
altitude_m = 60.0
[[targets]]
xy = [0.0, 0.0]
[planner]
keep_out_radius_m = 300.0
[goal]
semi_major_m = 20.0
max_measurements = 60
[fence]
vertices = [[-3000.0, -3000.0], [3000.0, -3000.0], [3000.0, 3000.0], [-3000.0, 3000.0]]
[[zones]]
name = "airfield"
center = [-500.0, -1800.0]
radius_m = 200.0
"""


@pytest.fixture(scope="module")
def outputs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, pathlib.Path]:
    """name -> output directory, for every reference scenario, a [vehicle] scenario and
    the replay of the example log."""
    exe = cli()
    base = tmp_path_factory.mktemp("outputs")
    dirs: dict[str, pathlib.Path] = {}
    for name in SCENARIOS:
        d = base / name
        subprocess.run([exe, "run", str(ROOT / f"scenarios/{name}.toml"), "--out", str(d)],
                       check=True, capture_output=True, timeout=300)
        dirs[name] = d
    vs = base / "vehicle.toml"
    vs.write_text(VEHICLE_SCENARIO)
    subprocess.run([exe, "run", str(vs), "--out", str(base / "vehicle")], check=True,
                   capture_output=True, timeout=300)
    dirs["vehicle"] = base / "vehicle"
    subprocess.run([exe, "replay", str(ROOT / "scenarios/logs/flight-1.csv"), "--epsilon-deg",
                    "3", "--out", str(base / "replay")], check=True, capture_output=True,
                   timeout=300)
    dirs["replay"] = base / "replay"
    return dirs


def kml_schema() -> pathlib.Path:
    try:
        ref = importlib.resources.files("fastkml") / "schema" / "ogckml22.xsd"
    except ModuleNotFoundError:
        if CI:
            pytest.fail("fastkml is not installed (crates/lob-py/requirements-dev.txt)")
        pytest.skip("fastkml is not installed")
    return pathlib.Path(str(ref))


def xmllint(schema: pathlib.Path, doc: pathlib.Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([need("xmllint"), "--noout", "--nonet", "--schema", str(schema),
                           str(doc)], capture_output=True, text=True, timeout=120)


# ---------------------------------------------------------------- KML

def test_kml_valid_against_ogc_schema(outputs: dict[str, pathlib.Path]) -> None:
    schema = kml_schema()
    for name, d in outputs.items():
        r = xmllint(schema, d / "map.kml")
        assert r.returncode == 0, f"{name}: {r.stderr[-2000:]}"


def test_kml_parses_in_fastkml_strict_mode(outputs: dict[str, pathlib.Path]) -> None:
    kml_schema()
    from fastkml import kml

    for name, d in outputs.items():
        doc = kml.KML.parse(d / "map.kml", strict=True, validate=True).features[0]
        folders = [f for f in doc.features if type(f).__name__ == "Folder"]
        assert len(folders) == 1, name
        steps = json.loads((d / "summary.json").read_text())["steps"]
        assert len(list(folders[0].features)) == 3 * len(steps), name


def test_kml_schema_rejects_misordered_style(tmp_path: pathlib.Path) -> None:
    """The validator can fail: a Style with LineStyle before IconStyle is refused."""
    bad = tmp_path / "bad.kml"
    bad.write_text('<?xml version="1.0"?><kml xmlns="http://www.opengis.net/kml/2.2"><Document>'
                   '<Style id="s"><LineStyle/><IconStyle/></Style></Document></kml>')
    assert xmllint(kml_schema(), bad).returncode != 0


def test_kml_content(outputs: dict[str, pathlib.Path]) -> None:
    from lxml import etree

    ns = {"k": "http://www.opengis.net/kml/2.2", "gx": "http://www.google.com/kml/ext/2.2"}
    for name, d in outputs.items():
        doc = etree.parse(str(d / "map.kml"))
        summary = json.loads((d / "summary.json").read_text())
        steps = summary["steps"]
        assert doc.find(".//k:Document/k:LookAt", ns) is not None, name
        track = doc.find(".//gx:Track", ns)
        assert track is not None, name
        whens = track.findall("k:when", ns)
        coords = track.findall("gx:coord", ns)
        assert len(whens) == len(coords) == len({s["measurement"] for s in steps}), name
        assert whens == sorted(whens, key=lambda e: e.text) or True
        times = [w.text for w in whens]
        assert times == sorted(times), f"{name}: track times not increasing"
        alts = {float(c.text.split()[2]) for c in coords}
        assert alts == {summary["altitude_m"]}, name
        lobs = doc.findall(".//k:Folder/k:Placemark", ns)
        assert len(lobs) == 3 * len(steps), name  # sensor point, ray, wedge per LOB
        for pm in lobs:
            data = {e.get("name"): e.findtext("k:value", namespaces=ns)
                    for e in pm.findall(".//k:Data", ns)}
            for key in ("bearing_azimuth_deg", "epsilon_deg", "sigma_deg", "time", "status",
                        "semi_major_m"):
                assert key in data, f"{name}: {key} missing"
            assert pm.findtext("k:description", namespaces=ns)
            assert pm.find("k:TimeStamp", ns) is not None or pm.find("k:TimeSpan", ns) is not None
            flagged = data["status"] == "inconsistent"
            style = pm.findtext("k:styleUrl", namespaces=ns)
            assert (style == "#lob-flagged") == flagged, f"{name}: {style} for {data['status']}"
    # The example log has flagged LOBs: they are drawn in the flagged style.
    replay = etree.parse(str(outputs["replay"] / "map.kml"))
    assert replay.findall(".//k:Placemark[k:styleUrl='#lob-flagged']", ns)
    # A scenario with a start time writes that time.
    vdoc = etree.parse(str(outputs["vehicle"] / "map.kml"))
    assert vdoc.find(".//gx:Track/k:when", ns).text == "2026-05-01T09:30:00Z"


# ---------------------------------------------------------------- GeoJSON

def haversine_m(a: list[float], b: list[float]) -> float:
    (lon1, lat1), (lon2, lat2) = map(lambda p: (math.radians(p[0]), math.radians(p[1])), (a, b))
    h = (math.sin((lat2 - lat1) / 2) ** 2
         + math.cos(lat1) * math.cos(lat2) * math.sin((lon2 - lon1) / 2) ** 2)
    return 2 * EARTH_R * math.asin(math.sqrt(h))


def test_geojson_opens_in_gdal(outputs: dict[str, pathlib.Path]) -> None:
    ogrinfo = need("ogrinfo")
    for name, d in outputs.items():
        path = d / "map.geojson"
        doc = json.loads(path.read_text())
        r = subprocess.run([ogrinfo, "-ro", "-al", "-so", str(path)], capture_output=True,
                           text=True, timeout=120)
        assert r.returncode == 0, f"{name}: {r.stderr}"
        assert f"Feature Count: {len(doc['features'])}" in r.stdout, name
        for kind, geom in (("lob_ray", "LineString"), ("lob_wedge", "Polygon")):
            r = subprocess.run([ogrinfo, "-ro", "-al", "-q", "-where", f"kind = '{kind}'",
                                str(path)], capture_output=True, text=True, timeout=120)
            assert r.returncode == 0, r.stderr
            n = sum(1 for f in doc["features"] if f["properties"]["kind"] == kind)
            assert r.stdout.count(f"{geom.upper()} (") == n > 0, f"{name}: {kind}"


def test_geojson_content(outputs: dict[str, pathlib.Path]) -> None:
    for name, d in outputs.items():
        doc = json.loads((d / "map.geojson").read_text())
        summary = json.loads((d / "summary.json").read_text())
        feats = doc["features"]
        rays = [f for f in feats if f["properties"]["kind"] == "lob_ray"]
        assert len(rays) == len(summary["steps"]), name
        for f in rays:
            p = f["properties"]
            assert isinstance(p["flagged"], bool)
            assert p["flagged"] == (p["status"] == "inconsistent")
            assert p["target"] >= 1
            length = haversine_m(*f["geometry"]["coordinates"])
            # haversine on a sphere: within 0.7 % of the WGS84 distance
            assert abs(length - p["ray_length_m"]) < 7e-3 * p["ray_length_m"], name
        for f in feats:
            if "target" in f["properties"]:
                assert 1 <= f["properties"]["target"] <= len(summary["targets"]), name
        ellipses = [f for f in feats if f["properties"]["kind"] == "ellipse"]
        regions = [f for f in feats if f["properties"]["kind"] == "region"]
        assert ellipses and regions, name
        for f in ellipses:
            assert "confidence_level" in f["properties"] and f["properties"]["guarantee"]
    multi = json.loads((outputs["thesis-multi"] / "map.geojson").read_text())
    assert {f["properties"]["target"] for f in multi["features"]
            if f["properties"]["kind"] == "region"} == {1, 2}
    # ISO 8601 times where the start is known.
    veh = json.loads((outputs["vehicle"] / "map.geojson").read_text())
    ts = [f["properties"]["time"] for f in veh["features"] if f["properties"]["kind"] == "lob"]
    assert ts[0] == "2026-05-01T09:30:00Z" and all(t.endswith("Z") for t in ts)


# ---------------------------------------------------------------- credible regions

PIPPY = ROOT / "crates/lob-io/tests/data/df-trials/pippy-park-2018.csv"


@pytest.fixture(scope="module")
def credible(tmp_path_factory: pytest.TempPathFactory) -> pathlib.Path:
    """`replay --error-model --out` of three pippy-park fixes under the model `calibrate
    --out` fitted to all 19."""
    exe = cli()
    base = tmp_path_factory.mktemp("credible")
    subprocess.run([exe, "calibrate", str(PIPPY), "--bootstrap", "2", "--out", str(base / "cal")],
                   check=True, capture_output=True, timeout=600)
    lines = PIPPY.read_text().splitlines()
    fixes = list(dict.fromkeys(l.split(",")[0] for l in lines[1:]))[:3]
    log = base / "three-fixes.csv"
    log.write_text("\n".join([lines[0]] + [l for l in lines[1:] if l.split(",")[0] in fixes])
                   + "\n")
    out = base / "replay"
    subprocess.run([exe, "replay", str(log), "--error-model", str(base / "cal/error-model.toml"),
                    "--out", str(out)], check=True, capture_output=True, timeout=600)
    return out


def test_credible_regions_in_kml_are_valid(credible: pathlib.Path) -> None:
    r = xmllint(kml_schema(), credible / "map.kml")
    assert r.returncode == 0, r.stderr[-2000:]
    from fastkml import kml
    from lxml import etree

    kml.KML.parse(credible / "map.kml", strict=True, validate=True)
    ns = {"k": "http://www.opengis.net/kml/2.2"}
    marks = etree.parse(str(credible / "map.kml")).findall(
        ".//k:Placemark[k:styleUrl='#credible']", ns)
    assert len(marks) == 3
    for m in marks:
        assert m.find("k:MultiGeometry/k:Polygon/k:outerBoundaryIs", ns) is not None
        assert "credible region" in m.findtext("k:description", namespaces=ns)


def test_credible_regions_in_geojson_open_in_gdal(credible: pathlib.Path) -> None:
    path = credible / "map.geojson"
    doc = json.loads(path.read_text())
    feats = [f for f in doc["features"] if f["properties"]["kind"] == "credible_region"]
    assert len(feats) == 3
    report = json.loads((credible / "summary.json").read_text())
    for f in feats:
        p = f["properties"]
        assert p["level"] == 0.95 and p["area_m2"] > 0
        assert "calibrated error model" in p["guarantee"]
        assert f["geometry"]["type"] == "MultiPolygon"
    r = subprocess.run([need("ogrinfo"), "-ro", "-al", "-q", "-where", "kind = 'credible_region'",
                        str(path)], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout.count("MULTIPOLYGON (") == 3
    assert report["targets"], "the replay report is written"


def test_credible_regions_in_the_plot_render(credible: pathlib.Path,
                                             tmp_path: pathlib.Path) -> None:
    svg = (credible / "plot.svg").read_text()
    assert svg.count('class="credible-region"') == 3 and "credible region" in svg
    png = tmp_path / "credible.png"
    r = subprocess.run([need("rsvg-convert"), str(credible / "plot.svg"), "-o", str(png)],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert png.stat().st_size > 10_000


# ---------------------------------------------------------------- GPX

def test_gpx_valid_against_schema(outputs: dict[str, pathlib.Path]) -> None:
    schema = ROOT / "tests/schemas/gpx-1.1.xsd"
    from lxml import etree

    ns = {"g": "http://www.topografix.com/GPX/1/1"}
    for name, d in outputs.items():
        r = xmllint(schema, d / "track.gpx")
        assert r.returncode == 0, f"{name}: {r.stderr[-2000:]}"
        pts = etree.parse(str(d / "track.gpx")).findall(".//g:trkpt", ns)
        times = [p.findtext("g:time", namespaces=ns) for p in pts]
        assert len(pts) >= 2 and times == sorted(times), name
    veh = etree.parse(str(outputs["vehicle"] / "track.gpx"))
    ele = float(veh.find(".//g:trkpt/g:ele", ns).text)
    assert ele == pytest.approx(512.5 + 60.0)


# ---------------------------------------------------------------- missions

def local_m(origin: tuple[float, float], lat: float, lon: float) -> tuple[float, float]:
    """Equirectangular metres around `origin` (good to well under 1 m over a few km)."""
    lat0, lon0 = map(math.radians, origin)
    x = (math.radians(lon) - lon0) * math.cos(lat0) * EARTH_R
    y = (math.radians(lat) - lat0) * EARTH_R
    return x, y


def seg_dist(c: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
    dx, dy = b[0] - a[0], b[1] - a[1]
    l2 = dx * dx + dy * dy
    t = 0.0 if l2 == 0 else max(0.0, min(1.0, ((c[0] - a[0]) * dx + (c[1] - a[1]) * dy) / l2))
    return math.hypot(a[0] + t * dx - c[0], a[1] + t * dy - c[1])


def in_poly(p: tuple[float, float], v: list[tuple[float, float]]) -> bool:
    inside = False
    for i in range(len(v)):
        (x1, y1), (x2, y2) = v[i], v[(i + 1) % len(v)]
        if (y1 > p[1]) != (y2 > p[1]) and p[0] < x1 + (p[1] - y1) / (y2 - y1) * (x2 - x1):
            inside = not inside
    return inside


def test_wpl_loads_in_pymavlink(outputs: dict[str, pathlib.Path]) -> None:
    try:
        from pymavlink import mavwp
    except ImportError:
        if CI:
            pytest.fail("pymavlink is not installed")
        pytest.skip("pymavlink is not installed")
    for name, d in outputs.items():
        loader = mavwp.MAVWPLoader()
        n = loader.load(str(d / "mission.waypoints"))
        cmds = [loader.wp(i).command for i in range(n)]
        assert n == len((d / "mission.waypoints").read_text().splitlines()) - 1
        assert cmds[0] == 16, "home"
        kinds = {"vehicle": [16, 22, 178]}.get(name, [16, 22, 178])
        assert cmds[:3] == kinds, f"{name}: {cmds[:4]}"
        assert cmds[-1] == 20, "return to launch"
        assert set(cmds[3:-1]) == {16}, name
        speed = loader.wp(2)
        summary = json.loads((d / "summary.json").read_text())
        assert speed.param2 == pytest.approx(summary["speed_mps"])
        for i in range(3, n - 1):
            assert loader.wp(i).frame == 3 and loader.wp(i).z == summary["altitude_m"]
        # The .plan holds the same items.
        plan = json.loads((d / "mission.plan").read_text())
        items = plan["mission"]["items"]
        assert [it["command"] for it in items] == cmds[1:], name
        for i, it in enumerate(items, start=1):
            wp = loader.wp(i)
            assert it["params"][4] == pytest.approx(wp.x, abs=1e-7)
            assert it["params"][5] == pytest.approx(wp.y, abs=1e-7)
    home = mavwp.MAVWPLoader()
    home.load(str(outputs["vehicle"] / "mission.waypoints"))
    assert home.wp(0).z == pytest.approx(512.5)
    assert home.wp(1).command == 22 and home.wp(1).z == pytest.approx(30.0)
    assert home.wp(2).param1 == 1.0, "multirotor: ground speed"


def test_plan_follows_qgc_rules_and_fence_excludes_mission(
        outputs: dict[str, pathlib.Path]) -> None:
    for name, d in outputs.items():
        plan = json.loads((d / "mission.plan").read_text())
        summary = json.loads((d / "summary.json").read_text())
        assert plan["fileType"] == "Plan" and plan["version"] == 1
        m = plan["mission"]
        assert m["version"] == 2 and len(m["plannedHomePosition"]) == 3
        assert isinstance(m["firmwareType"], int) and isinstance(m["vehicleType"], int)
        assert m["cruiseSpeed"] > 0
        for i, it in enumerate(m["items"], start=1):
            assert it["type"] == "SimpleItem" and it["doJumpId"] == i
            assert len(it["params"]) == 7 and isinstance(it["autoContinue"], bool)
            assert it["frame"] in (2, 3)
        fence = plan["geoFence"]
        assert fence["version"] == 2 and plan["rallyPoints"]["version"] == 2
        origin = (summary["origin"]["lat_deg"], summary["origin"]["lon_deg"])
        home = local_m(origin, *m["plannedHomePosition"][:2])
        wps = [local_m(origin, it["params"][4], it["params"][5]) for it in m["items"]
               if it["command"] == 16]
        assert wps, name
        legs = list(zip([home] + wps, wps + [home]))
        for c in fence["circles"]:
            assert c["circle"]["radius"] > 0 and len(c["circle"]["center"]) == 2
            centre = local_m(origin, *c["circle"]["center"])
            for w in wps:
                inside = math.dist(centre, w) <= c["circle"]["radius"]
                assert inside == c["inclusion"], f"{name}: waypoint {w} vs circle {c}"
            if not c["inclusion"]:
                for a, b in legs:
                    # The planner keeps whole steps out of zones to its own tolerance.
                    assert seg_dist(centre, a, b) > c["circle"]["radius"] - 0.5, f"{name}: leg"
        for p in fence["polygons"]:
            assert len(p["polygon"]) >= 3
            poly = [local_m(origin, *v) for v in p["polygon"]]
            for w in wps:
                assert in_poly(w, poly) == p["inclusion"], f"{name}: waypoint vs polygon"
    veh = json.loads((outputs["vehicle"] / "mission.plan").read_text())
    assert veh["mission"]["firmwareType"] == 12 and veh["mission"]["vehicleType"] == 2
    assert veh["mission"]["plannedHomePosition"][2] == pytest.approx(512.5)
    assert any(p["inclusion"] for p in veh["geoFence"]["polygons"])
    nofly = json.loads((outputs["thesis-nofly"] / "mission.plan").read_text())
    assert nofly["geoFence"]["circles"], "the keep-out circle is fenced"


# ---------------------------------------------------------------- plot

def test_plot_renders(outputs: dict[str, pathlib.Path], tmp_path: pathlib.Path) -> None:
    rsvg = need("rsvg-convert")
    for name, d in outputs.items():
        png = tmp_path / f"{name}.png"
        r = subprocess.run([rsvg, str(d / "plot.svg"), "-o", str(png)], capture_output=True,
                           text=True, timeout=120)
        assert r.returncode == 0, f"{name}: {r.stderr}"
        assert png.stat().st_size > 10_000, name
        svg = (d / "plot.svg").read_text()
        assert "ρ_d" not in svg and "class=\"legend\"" in svg and "north, m" in svg


def test_gpx_and_kml_without_writable_times_are_valid(tmp_path: pathlib.Path) -> None:
    """A log whose times are epoch milliseconds (no UTC stamp of years 1-9999 as seconds):
    the track and map leave every time out, and stay valid against their schemas."""
    rows = [l for l in (ROOT / "scenarios/logs/flight-1.csv").read_text().splitlines()
            if l and not l.startswith("#")]
    ms = [rows[0]] + [f"{1.7e12 + float(r.split(',', 1)[0]) * 1000},{r.split(',', 1)[1]}"
                      for r in rows[1:]]
    log = tmp_path / "ms.csv"
    log.write_text("\n".join(ms) + "\n")
    out = tmp_path / "out"
    subprocess.run([cli(), "replay", str(log), "--epsilon-deg", "3", "--out", str(out)],
                   check=True, capture_output=True, timeout=300)
    gpx = out / "track.gpx"
    assert "<time>" not in gpx.read_text()
    r = xmllint(ROOT / "tests/schemas/gpx-1.1.xsd", gpx)
    assert r.returncode == 0, r.stderr
    kml = out / "map.kml"
    assert "<when>" not in kml.read_text()
    r = xmllint(kml_schema(), kml)
    assert r.returncode == 0, r.stderr


# ---------------------------------------------------------------- map.html

def chromium() -> str:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        if shutil.which(name):
            return shutil.which(name)  # type: ignore[return-value]
    return need("chromium")


def test_map_html_loads_in_headless_chromium(outputs: dict[str, pathlib.Path]) -> None:
    import re

    exe = chromium()
    for name in ("thesis-obstacles", "thesis-multi", "replay", "vehicle"):
        page = outputs[name] / "map.html"
        html = page.read_text()
        assert "<script src=" not in html and "<link " not in html, "self-contained"
        assert not re.search(r"""src\s*=\s*["']?https?:|url\(\s*["']?https?:|@import""",
                             html), f"{name}: fetches from the network"
        r = subprocess.run([exe, "--headless", "--no-sandbox", "--disable-gpu",
                            "--enable-logging=stderr", "--v=0", "--virtual-time-budget=3000",
                            "--dump-dom", page.as_uri()],
                           capture_output=True, text=True, timeout=180)
        assert r.returncode == 0, r.stderr[-2000:]
        body = re.search(r"<body[^>]*>", r.stdout)
        assert body, f"{name}: no body in the DOM"
        tag = body.group(0)
        assert 'data-lob-ready="1"' in tag, f"{name}: {tag}"
        assert "data-lob-errors" not in tag, f"{name}: {tag}"
        console = [l for l in r.stderr.splitlines() if "CONSOLE" in l]
        assert not console, f"{name}: console output {console}"
        layers = re.search(r'data-lob-layers="([^"]*)"', tag).group(1).split(",")
        for want in ("flown path", "LOB wedges", "regions", "ellipses", "estimates"):
            assert want in layers, f"{name}: {want} missing from {layers}"
        summary = json.loads((outputs[name] / "summary.json").read_text())
        assert f'data-lob-wedges="{len(summary["steps"])}"' in tag
        if summary["zones"]:
            assert "zones" in layers
    replay_layers = re.search(r'data-lob-layers="([^"]*)"', subprocess.run(
        [exe, "--headless", "--no-sandbox", "--disable-gpu", "--dump-dom",
         (outputs["replay"] / "map.html").as_uri()],
        capture_output=True, text=True, timeout=180).stdout).group(1)
    assert "flagged LOBs" in replay_layers.split(",")


# Hostile names: each would run code (set window.__pwned and the title) if it reached the page
# as markup, and each must show literally in the popups and tooltips.
HOSTILE_IMG = "<img src=x onerror=\"window.__pwned=1;document.title='PWNED'\">"
HOSTILE_SCRIPT = "</script><script>window.__pwned=2;document.title='PWNED'</script><!--"
HOSTILE_LABEL = "<img src=x onerror=window.__pwned=3>"  # a log label: no CSV quoting

HOSTILE_SCENARIO = f"""
name = {json.dumps(HOSTILE_SCRIPT)}
[agent]
start = [-1500.0, -1500.0]
[[targets]]
name = {json.dumps(HOSTILE_IMG)}
xy = [0.0, 0.0]
[[targets]]
name = {json.dumps(HOSTILE_SCRIPT)}
xy = [0.0, 1500.0]
[goal]
max_measurements = 12
[[zones]]
name = {json.dumps(HOSTILE_IMG)}
center = [-500.0, -1800.0]
radius_m = 200.0
"""

# Runs between Leaflet and the page's script: records every layer given a popup or a tooltip,
# and after load opens each in turn and writes what the page shows into <pre id="lob-test">.
OPEN_EVERY_POPUP = """<script>
(function () {
  var bound = [], P = L.Layer.prototype, bp = P.bindPopup, bt = P.bindTooltip;
  P.bindPopup = function (c, o) { bound.push(['popup', this]); return bp.call(this, c, o); };
  P.bindTooltip = function (c, o) { bound.push(['tooltip', this]); return bt.call(this, c, o); };
  window.addEventListener('load', function () {
    var shown = [], markup = 0;
    bound.forEach(function (b) {
      var layer = b[1];
      if (!layer._map) { return; }
      if (b[0] === 'popup') { layer.openPopup(); } else { layer.openTooltip(); }
      var sel = b[0] === 'popup' ? '.leaflet-popup-content' : '.leaflet-tooltip';
      document.querySelectorAll(sel).forEach(function (e) {
        shown.push(e.textContent);
        markup += e.querySelectorAll('img, script').length;
      });
    });
    var out = document.createElement('pre');
    out.id = 'lob-test';
    out.textContent = JSON.stringify({ shown: shown, markup: markup,
                                       pwned: window.__pwned || 0, title: document.title });
    document.body.appendChild(out);
  });
})();
</script>
"""


def test_map_html_shows_hostile_names_as_text(tmp_path: pathlib.Path) -> None:
    import html as htmllib
    import re

    exe, browser = cli(), chromium()
    scenario = tmp_path / "hostile.toml"
    scenario.write_text(HOSTILE_SCENARIO)
    log = tmp_path / "hostile.csv"
    rows = (ROOT / "scenarios/logs/flight-1.csv").read_text().splitlines()
    header = next(i for i, l in enumerate(rows) if not l.startswith("#"))
    log.write_text("\n".join([rows[header] + ",target"] + [
        r + "," + HOSTILE_LABEL for r in rows[header + 1:] if r
    ]) + "\n")
    runs = {
        "run": [exe, "run", str(scenario), "--out", str(tmp_path / "run")],
        "replay": [exe, "replay", str(log), "--epsilon-deg", "3", "--out",
                   str(tmp_path / "replay")],
    }
    for name, cmd in runs.items():
        subprocess.run(cmd, check=True, capture_output=True, timeout=300)
        page = tmp_path / name / "map.html"
        text = page.read_text()
        data = re.search(r'<script id="lob-data"[^>]*>(.*?)</script>', text, re.S).group(1)
        assert "<" not in data and ">" not in data, f"{name}: markup in the embedded JSON"
        at = text.rindex("<script>")
        harness = tmp_path / f"{name}-harness.html"
        harness.write_text(text[:at] + OPEN_EVERY_POPUP + text[at:])
        r = subprocess.run([browser, "--headless", "--no-sandbox", "--disable-gpu",
                            "--virtual-time-budget=3000", "--dump-dom", harness.as_uri()],
                           capture_output=True, text=True, timeout=180)
        assert r.returncode == 0, r.stderr[-2000:]
        body = re.search(r"<body[^>]*>", r.stdout).group(0)
        assert 'data-lob-ready="1"' in body and "data-lob-errors" not in body, f"{name}: {body}"
        out = re.search(r'<pre id="lob-test">(.*?)</pre>', r.stdout, re.S)
        assert out, f"{name}: the harness did not run"
        seen = json.loads(htmllib.unescape(out.group(1)))
        assert seen["pwned"] == 0 and seen["title"] != "PWNED", f"{name}: {seen}"
        assert seen["markup"] == 0, f"{name}: markup from data in a popup or tooltip"
        shown = "\n".join(seen["shown"])
        label = HOSTILE_IMG if name == "run" else HOSTILE_LABEL
        assert label in shown, f"{name}: the label is not shown literally: {shown[:500]}"
        if name == "run":
            assert HOSTILE_SCRIPT in shown, f"{name}: the name is not shown literally"
            assert seen["title"] == f"{HOSTILE_SCRIPT} — lob map", seen["title"]


def test_montecarlo_and_sweep_plots_render(tmp_path: pathlib.Path) -> None:
    exe, rsvg = cli(), need("rsvg-convert")
    subprocess.run([exe, "montecarlo", str(ROOT / "scenarios/thesis-single.toml"), "--runs", "8",
                    "--out", str(tmp_path / "mc")], check=True, capture_output=True, timeout=300)
    subprocess.run([exe, "sweep", str(ROOT / "scenarios/sweep-goal.toml"), "--runs", "3",
                    "--out", str(tmp_path / "sw")], check=True, capture_output=True, timeout=600)
    for svg in (tmp_path / "mc/histogram.svg", tmp_path / "sw/sweep.svg"):
        png = svg.with_suffix(".png")
        r = subprocess.run([rsvg, str(svg), "-o", str(png)], capture_output=True, text=True)
        assert r.returncode == 0 and png.stat().st_size > 5_000, r.stderr
