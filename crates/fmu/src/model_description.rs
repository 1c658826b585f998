//! `modelDescription.xml` of the controller FMU (FMI 2.0 Co-Simulation).

use crate::variables::{
    parameter_values, ACTIVE_STYLE_VR, FAULT_INPUT_VR, INPUTS, INPUT_VR, PARAMETERS, PARAMETER_VR,
    REAL_OUTPUTS, REAL_OUTPUT_VR, STATUS_VR, STYLE_VR, UNITS,
};
use std::fmt::Write as _;
use steerfeel_core::{Calibration, Style};

/// The FMU's model identifier: the name of its shared library.
pub const MODEL_IDENTIFIER: &str = "steerfeel_controller";

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The model description of an FMU with `calibration` baked in, starting on `style`.
pub fn model_description(calibration: &Calibration, style: Style, guid: &str) -> String {
    let mut x = String::new();
    let w = &mut x;
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        w,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{MODEL_IDENTIFIER}" guid="{guid}" description="steerfeel personalized EPS steering-feel controller, stepped at 1 kHz (communication steps: multiples of 1 ms, inputs held)" generationTool="steerfeel {}" variableNamingConvention="flat" numberOfEventIndicators="0">"#,
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="false" canSerializeFMUstate="false" providesDirectionalDerivative="false"/>"#
    );
    let _ = writeln!(w, "  <UnitDefinitions>");
    for (name, [kg, m, s, rad]) in UNITS {
        let mut base = String::new();
        for (k, v) in [("kg", kg), ("m", m), ("s", s), ("rad", rad)] {
            if v != 0 {
                let _ = write!(base, r#" {k}="{v}""#);
            }
        }
        let _ = writeln!(
            w,
            r#"    <Unit name="{}"><BaseUnit{base}/></Unit>"#,
            escape(name)
        );
    }
    let _ = writeln!(w, "  </UnitDefinitions>");
    let _ = writeln!(w, "  <TypeDefinitions>");
    let _ = writeln!(w, r#"    <SimpleType name="Style"><Enumeration>"#);
    for s in Style::ALL {
        let _ = writeln!(
            w,
            r#"      <Item name="{}" value="{}"/>"#,
            s.name(),
            s.index()
        );
    }
    let _ = writeln!(w, "    </Enumeration></SimpleType>");
    let _ = writeln!(w, "  </TypeDefinitions>");
    let _ = writeln!(
        w,
        r#"  <DefaultExperiment startTime="0" stepSize="0.001"/>"#
    );
    let _ = writeln!(w, "  <ModelVariables>");
    // Index of each variable in the list (1-based), for the model structure.
    let mut index = 0;
    let mut outputs = Vec::new();
    for (i, (name, unit, desc)) in INPUTS.iter().enumerate() {
        index += 1;
        let _ = writeln!(
            w,
            r#"    <ScalarVariable name="{name}" valueReference="{}" causality="input" variability="continuous" description="{}"><Real unit="{}" start="0"/></ScalarVariable>"#,
            INPUT_VR + i as u32,
            escape(desc),
            escape(unit)
        );
    }
    for (i, (name, unit, desc)) in REAL_OUTPUTS.iter().enumerate() {
        index += 1;
        outputs.push(index);
        let _ = writeln!(
            w,
            r#"    <ScalarVariable name="{name}" valueReference="{}" causality="output" variability="continuous" initial="exact" description="{}"><Real unit="{}" start="0"/></ScalarVariable>"#,
            REAL_OUTPUT_VR + i as u32,
            escape(desc),
            escape(unit)
        );
    }
    for (vr, name, desc) in [
        (STATUS_VR, "status", "Step status: 0 ok, 1 limited, 2 fault (output ramping to zero), 3 recovering"),
        (FAULT_INPUT_VR, "fault_input", "Faulted input: 0 none, 1 torsion_bar_torque_nm, 2 steering_wheel_angle_rad, 3 steering_wheel_rate_radps, 4 speed_mps, 5 lateral_accel_mps2, 6 yaw_rate_radps, 7 internal, 8 column_angle_rad"),
    ] {
        index += 1;
        outputs.push(index);
        let _ = writeln!(
            w,
            r#"    <ScalarVariable name="{name}" valueReference="{vr}" causality="output" variability="discrete" initial="exact" description="{}"><Integer start="0"/></ScalarVariable>"#,
            escape(desc)
        );
    }
    index += 1;
    outputs.push(index);
    let _ = writeln!(
        w,
        r#"    <ScalarVariable name="active_style" valueReference="{ACTIVE_STYLE_VR}" causality="output" variability="discrete" initial="exact" description="Style with the largest blend weight"><Enumeration declaredType="Style" start="{}"/></ScalarVariable>"#,
        style.index()
    );
    let _ = writeln!(
        w,
        r#"    <ScalarVariable name="style" valueReference="{STYLE_VR}" causality="parameter" variability="tunable" initial="exact" description="Requested style: the controller starts fully on its map; later changes blend over feel.blend_time_s"><Enumeration declaredType="Style" start="{}"/></ScalarVariable>"#,
        style.index()
    );
    for (i, (p, v)) in PARAMETERS
        .iter()
        .zip(parameter_values(calibration))
        .enumerate()
    {
        let max = p
            .max
            .map(|m| format!(r#" max="{m:?}""#))
            .unwrap_or_default();
        let _ = writeln!(
            w,
            r#"    <ScalarVariable name="{}" valueReference="{}" causality="parameter" variability="fixed" initial="exact" description="{}"><Real unit="{}" min="{:?}"{max} start="{v:?}"/></ScalarVariable>"#,
            p.name,
            PARAMETER_VR + i as u32,
            escape(p.description),
            escape(p.unit),
            p.min
        );
    }
    let _ = writeln!(w, "  </ModelVariables>");
    let _ = writeln!(w, "  <ModelStructure>");
    let _ = writeln!(w, "    <Outputs>");
    for i in &outputs {
        let _ = writeln!(w, r#"      <Unknown index="{i}" dependencies=""/>"#);
    }
    let _ = writeln!(w, "    </Outputs>");
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}
