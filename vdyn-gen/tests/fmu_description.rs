//! `vdyn_gen::fmu` without a compiler: the truck's FMU variables and `modelDescription.xml`
//! (FMI 2.0 co-simulation, read back with quick-xml), the wrapper binding, and the refusal of
//! a model that is not a vehicle.

use quick_xml::events::Event;
use quick_xml::Reader;

fn load(
    name: &str,
) -> (
    vdyn_formulation::model::Model,
    vdyn_gen::codegen::plan::Plan,
) {
    let path = format!("{}/../models/{name}.yaml", env!("CARGO_MANIFEST_DIR"));
    let model = vdyn_gen::load_model(std::path::Path::new(&path)).unwrap();
    let analysis = vdyn_gen::Analysis::new(&model);
    let plan = vdyn_gen::codegen::plan(&model, &analysis, &format!("models/{name}.yaml")).unwrap();
    (model, plan)
}

/// `(name, valueReference, causality, variability, unit, start)` of every ScalarVariable.
type Variable = (String, u32, String, String, Option<String>, Option<f64>);

fn variables(xml: &str) -> (Vec<Variable>, Vec<String>, Vec<(String, String)>) {
    let mut reader = Reader::from_str(xml);
    let (mut vars, mut units, mut other) = (Vec::new(), Vec::new(), Vec::new());
    let mut current: Option<Variable> = None;
    loop {
        match reader.read_event().unwrap() {
            Event::Eof => break,
            Event::Start(e) | Event::Empty(e) => {
                let attr = |k: &str| e.try_get_attribute(k).unwrap().map(|a| a.value.to_string());
                match e.name().into_inner() {
                    "ScalarVariable" => {
                        current = Some((
                            attr("name").unwrap(),
                            attr("valueReference").unwrap().parse().unwrap(),
                            attr("causality").unwrap(),
                            attr("variability").unwrap(),
                            None,
                            None,
                        ))
                    }
                    "Real" => {
                        let mut v = current.take().unwrap();
                        v.4 = attr("unit");
                        v.5 = attr("start").map(|s| s.parse().unwrap());
                        vars.push(v);
                    }
                    "Unit" => units.push(attr("name").unwrap()),
                    "DefaultExperiment" => {
                        other.push(("stepSize".into(), attr("stepSize").unwrap()))
                    }
                    "CoSimulation" => {
                        for k in [
                            "modelIdentifier",
                            "canGetAndSetFMUstate",
                            "canSerializeFMUstate",
                        ] {
                            other.push((k.into(), attr(k).unwrap()));
                        }
                    }
                    _ => {}
                }
            }
            _ => {}
        }
    }
    (vars, units, other)
}

#[test]
fn the_truck_model_description_lists_inputs_channels_and_tunable_parameters() {
    let (model, plan) = load("truck");
    let spec = vdyn_gen::fmu::spec(&model, &plan, 80.0 / 3.6).unwrap();
    let xml = vdyn_gen::fmu::model_description(&spec);
    assert_eq!(
        xml,
        vdyn_gen::fmu::model_description(&spec),
        "deterministic"
    );
    let (vars, units, other) = variables(&xml);
    let by = |c: &str| vars.iter().filter(|v| v.2 == c).collect::<Vec<_>>();
    let inputs = by("input");
    assert_eq!(inputs.len(), 7);
    assert_eq!(
        (inputs[0].0.as_str(), inputs[0].1),
        ("steering_wheel_angle", 0)
    );
    assert_eq!(inputs[1].4.as_deref(), Some("N m"));
    let outputs = by("output");
    // the kernel's channels less those named as inputs (the steering-wheel angle and the
    // input channels: they are the FMU's inputs already)
    assert_eq!(outputs.len(), plan.outputs.len() - 7);
    assert!(!outputs.iter().any(|v| v.0 == "brake_torque_fl"));
    let ay = outputs.iter().find(|v| v.0 == "ay").unwrap();
    assert_eq!((ay.1, ay.4.as_deref()), (1006, Some("m/s^2")));
    assert!(outputs
        .iter()
        .any(|v| v.0 == "tyre_fl_mz" && v.4.as_deref() == Some("N m")));
    assert!(outputs.iter().all(|v| v.3 == "continuous" && v.5.is_none()));
    let parameters = by("parameter");
    let find = |n: &str| {
        parameters
            .iter()
            .find(|v| v.0 == n)
            .unwrap_or_else(|| panic!("{n}"))
    };
    assert_eq!(find("initial_speed").5, Some(80.0 / 3.6));
    assert_eq!(find("initial_speed").3, "fixed");
    let chassis = model.bodies.iter().find(|b| b.name == "chassis").unwrap();
    assert_eq!(find("mass_chassis").5, Some(chassis.mass));
    assert_eq!(find("mass_chassis").3, "tunable");
    // the settled CoG, behind the front axle and above the ground
    let cog_x = find("cog_x").5.unwrap();
    assert!(cog_x < -0.5 && find("cog_z").5.unwrap() > 0.3, "{cog_x}");
    assert_eq!(find("tyre_fl_lmuy").5, Some(1.0));
    for v in &vars {
        if let Some(u) = &v.4 {
            assert!(units.contains(u), "unit {u} of {} is defined", v.0);
        }
    }
    let mut names: Vec<&str> = vars.iter().map(|v| v.0.as_str()).collect();
    names.sort();
    names.dedup();
    assert_eq!(names.len(), vars.len(), "names are unique");
    assert!(other.contains(&("stepSize".into(), "0.001".into())));
    assert!(other.contains(&("modelIdentifier".into(), "truck".into())));
    assert!(other.contains(&("canSerializeFMUstate".into(), "true".into())));
    // the binding names every parameter's C place
    let header = vdyn_gen::fmu::binding_header(&spec);
    assert!(header.contains(&format!("#define VDYN_FMU_GUID \"{}\"", spec.guid)));
    assert!(header.contains("&p->tyre_fl.lmuy;"), "{header}");
    assert!(header.contains("truck_compute_outputs(p, s->q, s->qd, s->qdd, u, y->y, &clamps)"));
}

#[test]
fn a_model_without_a_vehicle_has_no_fmu() {
    let (model, plan) = load("floating_tree");
    let e = vdyn_gen::fmu::spec(&model, &plan, 0.0)
        .unwrap_err()
        .to_string();
    assert!(e.contains("not a vehicle"), "{e}");
}
