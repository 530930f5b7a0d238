//! `map.html`: one self-contained page (Leaflet 1.9.4 inlined from
//! `crates/lob-cli/assets/leaflet/`, no network at view time, no base tiles) that shows the
//! data of `map.geojson`: the path, LOB wedges (flagged ones in their own colour), region and
//! ellipse per target, estimates, truths, keep-out circles, zones and the fence, with a layer
//! switch and a LOB slider that steps through the mission (wedges and path up to LOB k).
//!
//! When the page has drawn its layers it writes them into `<body data-lob-layers="…">` and
//! sets `data-lob-ready="1"` (any script error: `data-lob-errors`), so a headless browser
//! can check it (`tests/outputs`).

use super::model::RunReport;
use super::xml::escape as esc;

const LEAFLET_JS: &str = include_str!("../../assets/leaflet/leaflet.js");
const LEAFLET_CSS: &str = include_str!("../../assets/leaflet/leaflet.css");

/// Script text (lob's own, never input) safe inside a `<script>` element.
fn script_safe(s: &str) -> String {
    s.replace("</", "<\\/")
}

/// JSON text safe inside a `<script>` element whatever its strings hold: `<`, `>` and `&`
/// (which JSON has only inside strings) as `\u` escapes, so no string can end the element
/// (`</script>`) or open a comment (`<!--`) in it; `JSON.parse` reads the same value.
fn json_in_script(json: &str) -> String {
    let mut o = String::with_capacity(json.len());
    for c in json.chars() {
        match c {
            '<' => o.push_str("\\u003c"),
            '>' => o.push_str("\\u003e"),
            '&' => o.push_str("\\u0026"),
            c => o.push(c),
        }
    }
    o
}

const PAGE_JS: &str = r#"
(function () {
  var errors = [];
  window.addEventListener('error', function (e) {
    errors.push(String(e.message));
    document.body.setAttribute('data-lob-errors', errors.join(' | '));
  });
  var data = JSON.parse(document.getElementById('lob-data').textContent);
  var map = L.map('map', { preferCanvas: false, zoomSnap: 0.25 });
  var nLobs = data.features.filter(function (f) { return f.properties.kind === 'lob_wedge'; }).length;
  // Many wedges overlap: keep their total ink about constant.
  var ink = Math.min(0.08, Math.max(0.006, 2 / Math.max(1, nLobs)));
  L.control.scale({ imperial: false }).addTo(map);
  var styles = {
    path: { color: '#333333', weight: 2 },
    lob_wedge: { color: '#ff7f0e', weight: 0.5, fillOpacity: ink, opacity: Math.min(0.5, 4 * ink) },
    lob_wedge_flagged: { color: '#c2185b', weight: 1.5, fillOpacity: 0.15, dashArray: '4 3' },
    region: { color: '#1f77b4', weight: 2, fillOpacity: 0.35 },
    ellipse: { color: '#2ca02c', weight: 2, fillOpacity: 0 },
    keep_out: { color: '#d62728', weight: 1.5, dashArray: '5 4', fillOpacity: 0 },
    no_fly: { color: '#d62728', weight: 1.5, fillOpacity: 0.25 },
    fence: { color: '#555555', weight: 2, dashArray: '8 4', fillOpacity: 0 }
  };
  var groups = {
    'flown path': L.layerGroup(), 'LOB wedges': L.layerGroup(), 'flagged LOBs': L.layerGroup(),
    'regions': L.layerGroup(), 'ellipses': L.layerGroup(), 'estimates': L.layerGroup(),
    'truths': L.layerGroup(), 'keep-out': L.layerGroup(), 'zones': L.layerGroup(),
    'fence': L.layerGroup()
  };
  // Every string of the data reaches the page as text (textContent), never as markup.
  function text(tag, s) {
    var e = document.createElement(tag);
    e.textContent = String(s);
    return e;
  }
  function props(p) {
    var box = document.createElement('div');
    for (var k in p) {
      if (p[k] !== null && k !== 'kind') {
        if (box.childNodes.length) { box.appendChild(document.createElement('br')); }
        box.appendChild(text('b', k));
        box.appendChild(document.createTextNode(': ' + p[k]));
      }
    }
    return box;
  }
  var wedges = [], pathLatLngs = [], bounds = L.latLngBounds([]);
  data.features.forEach(function (f) {
    var p = f.properties, kind = p.kind, layer;
    if (kind === 'lob' || kind === 'lob_ray') { return; }
    if (kind === 'estimate' || kind === 'truth') {
      var c = f.geometry.coordinates;
      layer = L.circleMarker([c[1], c[0]], kind === 'estimate'
        ? { radius: 6, color: '#e377c2', weight: 3, fillOpacity: 0 }
        : { radius: 4, color: '#000000', fillColor: '#000000', fillOpacity: 1 });
      layer.bindTooltip(text('span', (p.name || '') + ' ' + kind));
    } else {
      var style = styles[kind === 'lob_wedge' && p.flagged ? 'lob_wedge_flagged' : kind] || {};
      layer = L.geoJSON(f, { style: function () { return style; } });
    }
    layer.bindPopup(props(p));
    var g = { path: 'flown path', lob_wedge: p.flagged ? 'flagged LOBs' : 'LOB wedges',
              region: 'regions', ellipse: 'ellipses', estimate: 'estimates', truth: 'truths',
              keep_out: 'keep-out', no_fly: 'zones', fence: 'fence' }[kind];
    if (!g) { return; }
    if (kind === 'lob_wedge') { wedges.push({ index: p.index, layer: layer, group: groups[g] }); }
    if (kind === 'path') {
      pathLatLngs = f.geometry.coordinates.map(function (c) { return [c[1], c[0]]; });
      return;
    }
    if (kind !== 'lob_wedge' && layer.getBounds) { bounds.extend(layer.getBounds()); }
    if (layer.getLatLng) { bounds.extend(layer.getLatLng()); }
    groups[g].addLayer(layer);
  });
  var path = L.polyline(pathLatLngs, styles.path);
  groups['flown path'].addLayer(path);
  if (pathLatLngs.length) { bounds.extend(path.getBounds()); }
  var current = L.layerGroup().addTo(map);
  var n = wedges.length;
  var slider = document.getElementById('lob-slider');
  var label = document.getElementById('lob-label');
  slider.max = String(n);
  slider.value = String(n);
  function show(k) {
    wedges.forEach(function (w) {
      if (w.index <= k) { w.group.addLayer(w.layer); } else { w.group.removeLayer(w.layer); }
    });
    var last = wedges.filter(function (w) { return w.index === k; })[0];
    current.clearLayers();
    if (last) {
      current.addLayer(L.geoJSON(last.layer.toGeoJSON(),
        { style: function () { return { color: '#000', weight: 2, fillOpacity: 0.1 }; } }));
    }
    var m = Math.max(1, Math.round(pathLatLngs.length * (n ? k / n : 1)));
    path.setLatLngs(pathLatLngs.slice(0, m));
    label.textContent = 'LOB ' + k + ' of ' + n;
  }
  slider.addEventListener('input', function () { show(Number(slider.value)); });
  var present = [], shown = {};
  for (var name in groups) {
    var has = groups[name].getLayers().length > 0 || wedges.some(function (w) {
      return w.group === groups[name];
    });
    if (has) {
      groups[name].addTo(map);
      present.push(name);
      shown[name] = groups[name];
    }
  }
  L.control.layers(null, shown, { collapsed: false }).addTo(map);
  show(n);
  if (bounds.isValid()) { map.fitBounds(bounds.pad(0.15)); } else { map.setView([0, 0], 2); }
  document.body.setAttribute('data-lob-layers', present.join(','));
  document.body.setAttribute('data-lob-wedges', String(n));
  document.body.setAttribute('data-lob-ready', errors.length ? '0' : '1');
})();
"#;

/// The HTML page of a mission.
pub fn page(r: &RunReport) -> String {
    let geojson = super::geojson::map(r);
    let title = esc(&r.scenario);
    let origin = if r.origin.is_default {
        " (no [origin]: placed at 0°, 0°)"
    } else {
        ""
    };
    // Leaflet's CSS names marker and layer-switch images the page does not use (no markers,
    // an expanded layer switch): drop those URLs so nothing is fetched.
    let css = LEAFLET_CSS
        .replace("url(images/layers.png)", "none")
        .replace("url(images/layers-2x.png)", "none")
        .replace("url(images/marker-icon.png)", "none");
    format!(
        r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{title} — lob map</title>
<style>
{css}
html, body {{ margin: 0; height: 100%; font-family: sans-serif; }}
#bar {{ padding: 6px 10px; background: #f4f4f4; border-bottom: 1px solid #ccc; font-size: 14px; }}
#bar input {{ width: 30%; vertical-align: middle; }}
#bar {{ white-space: nowrap; overflow: hidden; }}
#map {{ position: absolute; top: 40px; bottom: 0; left: 0; right: 0; background: #ffffff; }}
</style>
</head>
<body>
<div id="bar"><b>{title}</b>{origin} &nbsp; <label for="lob-slider">LOBs:</label>
<input id="lob-slider" type="range" min="0" max="0" step="1" value="0"> <span id="lob-label"></span></div>
<div id="map"></div>
<script id="lob-data" type="application/json">{data}</script>
<script>
{leaflet}
</script>
<script>
{page}
</script>
</body>
</html>
"#,
        data = json_in_script(geojson.trim_end()),
        leaflet = script_safe(LEAFLET_JS),
        page = PAGE_JS,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_in_a_script_element_cannot_end_it() {
        let hostile =
            r#"{"name":"</script><script>alert(1)</script><!--<img src=x onerror=alert(1)>&amp;"}"#;
        let safe = json_in_script(hostile);
        assert!(!safe.contains('<') && !safe.contains('>') && !safe.contains('&'));
        let back: serde_json::Value = serde_json::from_str(&safe).unwrap();
        let orig: serde_json::Value = serde_json::from_str(hostile).unwrap();
        assert_eq!(back, orig);
    }

    #[test]
    fn the_page_builds_no_markup_from_data() {
        // Strings reach the page only through textContent / text nodes.
        assert!(!PAGE_JS.contains("innerHTML"));
        assert!(!PAGE_JS.contains("'<b>'"));
        assert!(PAGE_JS.contains("bindTooltip(text("));
        assert!(PAGE_JS.contains("bindPopup(props("));
    }
}
