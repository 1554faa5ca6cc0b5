//! The JSON of the show: schema, round trip, what it names.

use super::support::*;
use crate::{sample, Show, SCHEMA};

#[test]
fn json_round_trips_and_names_its_schema() {
    let s = show(3, 2, &[&[(0, 0), (1, 0), (1, 1), (2, 1)], &[(2, 0), (2, 0)]]);
    let text = s.to_json();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["schema"], SCHEMA);
    assert_eq!(v["ozomapf_version"], ozomapf_core::VERSION);
    assert_eq!(v["plan"]["semantics"], "standard");
    assert_eq!(v["plan"]["sum_of_costs"], 3);
    assert_eq!(v["plan"]["valid"], true);
    assert!(v["plan"]["digest"].as_str().unwrap().starts_with("fnv1a64:"));
    assert_eq!(v["profile"]["name"], "prototype");
    assert_eq!(v["agents"][0]["path"][0]["kind"], "line");
    assert_eq!(v["agents"][0]["keyframes"]["p"][0], serde_json::json!([0.0, 0.0]));
    let back = Show::from_json(&text, "s.json").unwrap();
    assert_eq!(back, s);
    assert_eq!(sample(&back, 1.3), sample(&s, 1.3));
    assert_eq!(Show::from_json(&s.to_json_pretty(), "s.json").unwrap(), s);
}

#[test]
fn digest_tells_plans_apart() {
    let a = show(3, 2, &[&[(0, 0), (1, 0), (2, 0)]]);
    let b = show(3, 2, &[&[(0, 0), (0, 0), (1, 0), (2, 0)]]);
    assert_ne!(a.plan.digest, b.plan.digest);
    assert_eq!(a.plan.digest, show(3, 2, &[&[(0, 0), (1, 0), (2, 0)]]).plan.digest);
}

#[test]
fn other_schemas_and_bad_json_are_refused() {
    let e = Show::from_json("{\"schema\": \"ozomapf.show/2\"}", "s.json").unwrap_err();
    assert!(e.message.contains("ozomapf.show/2"));
    assert!(Show::from_json("{}", "s.json").unwrap_err().message.contains("schema"));
    let e = Show::from_json("{\n\n[", "s.json").unwrap_err();
    assert_eq!(e.line, Some(3));
    assert!(Show::from_json("{\"schema\": \"ozomapf.show/1\"}", "s.json").is_err());
}

#[test]
fn frame_json_has_the_documented_fields() {
    let s = show(3, 1, &[&[(0, 0), (1, 0), (2, 0)]]);
    let v: serde_json::Value = serde_json::from_str(&sample(&s, 1.0).to_json()).unwrap();
    assert_eq!(v["phase"], "run");
    let a = &v["agents"][0];
    for key in ["name", "p", "heading_deg", "s_mm", "ends", "pieces", "bars", "uturns", "arrow"] {
        assert!(a.get(key).is_some(), "{key}");
    }
    let piece = &a["pieces"][0];
    for key in ["kind", "s0_mm", "s1_mm", "from", "to", "band", "color", "rgb", "order"] {
        assert!(piece.get(key).is_some(), "{key}");
    }
}

#[test]
fn tight_uturns_are_in_the_show_and_shows_without_them_still_read() {
    // The twin's counterexample on a 4 x 2 grid: (0,0) (1,0) (0,0) (1,0), two U-turns in a row.
    let s = show(4, 2, &[&[(0, 0), (1, 0), (0, 0), (1, 0), (1, 0), (2, 0)], &[(3, 1), (3, 1)]]);
    let w: Vec<(&str, usize)> = s.tight_uturns.iter().map(|w| (w.agent.as_str(), w.t)).collect();
    assert_eq!(w, vec![("a1", 1)]);
    let mut v: serde_json::Value = serde_json::from_str(&s.to_json()).unwrap();
    assert_eq!(v["tight_uturns"][0]["tile"], serde_json::json!([1, 0]));
    // A show written before the field was added reads as one without warnings.
    v.as_object_mut().unwrap().remove("tight_uturns");
    let old = Show::from_json(&v.to_string(), "old.json").unwrap();
    assert!(old.tight_uturns.is_empty());
    assert!(show(3, 2, &[&[(0, 0), (1, 0), (0, 0), (0, 0), (1, 0)]]).tight_uturns.is_empty());
}
