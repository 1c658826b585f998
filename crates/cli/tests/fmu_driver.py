"""Drives the steerfeel controller FMU with FMPy's FMI 2.0 co-simulation API (for cli_fmu.rs).

    fmu_driver.py replay FMU INPUTS.csv STEP_MS
        Instantiates the FMU, then for each row of INPUTS.csv (a header, then the six inputs in the
        order of the FMU's inputs) sets the inputs, calls fmi2DoStep(k h, h) with h = STEP_MS ms and
        prints `R assist_command_nm status fault_input` per step (repr: exact round trip; lines
        without the `R` are the FMU's log).
    fmu_driver.py simulate FMU INPUTS.csv
        The same replay through `fmpy.simulate_fmu`, FMPy's own co-simulation master: INPUTS.csv
        becomes its input table (row k at t = k ms), 1 ms communication steps, and the result's
        rows after t = 0 are printed as `R assist_command_nm status fault_input`.
    fmu_driver.py param FMU INPUTS.csv NAME VALUE
        As replay with 1 ms steps, with the Real parameter NAME set to VALUE before initialization;
        prints `E <exception>` instead when the FMU refuses it.
    fmu_driver.py twins FMU INPUTS.csv
        Two instances in one process: A runs the inputs, is reset and runs them again interleaved
        step by step with B; prints the largest difference between the three runs' commands.
"""
import csv
import sys

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave

INPUTS = [
    "torsion_bar_torque_nm",
    "steering_wheel_angle_rad",
    "steering_wheel_rate_radps",
    "column_angle_rad",
    "speed_mps",
    "lateral_accel_mps2",
    "yaw_rate_radps",
]


def open_fmu(path):
    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    return md, vr, extract(path)


def instance(md, unzipdir, name):
    s = FMU2Slave(
        guid=md.guid,
        unzipDirectory=unzipdir,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName=name,
    )
    s.instantiate()
    start(s)
    return s


def start(s):
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()


def rows_of(path):
    with open(path) as f:
        rows = list(csv.reader(f))[1:]
    return [[float(x) for x in r] for r in rows]


def main():
    mode, path, inputs = sys.argv[1], sys.argv[2], sys.argv[3]
    md, vr, unzipdir = open_fmu(path)
    ins = [vr[n] for n in INPUTS]
    rows = rows_of(inputs)
    if mode in ("replay", "param"):
        h = int(sys.argv[4]) * 1e-3 if mode == "replay" else 1e-3
        if mode == "replay":
            s = instance(md, unzipdir, "replay")
        else:
            s = FMU2Slave(
                guid=md.guid,
                unzipDirectory=unzipdir,
                modelIdentifier=md.coSimulation.modelIdentifier,
                instanceName="param",
            )
            s.instantiate()
            s.setReal([vr[sys.argv[4]]], [float(sys.argv[5])])
            try:
                start(s)
            except Exception as e:  # FMPy raises on fmi2Error
                print(f"E {e}")
                s.freeInstance()
                return
        out = []
        for k, row in enumerate(rows):
            s.setReal(ins, row)
            s.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
            a = s.getReal([vr["assist_command_nm"]])[0]
            st, fi = s.getInteger([vr["status"], vr["fault_input"]])
            out.append(f"R {a!r} {st} {fi}")
        s.terminate()
        s.freeInstance()
        print("\n".join(out))
    elif mode == "simulate":
        h = 1e-3
        table = np.array(
            [(k * h, *row) for k, row in enumerate(rows)],
            dtype=[("time", np.float64)] + [(n, np.float64) for n in INPUTS],
        )
        result = simulate_fmu(
            path,
            start_time=0.0,
            stop_time=len(rows) * h,
            step_size=h,
            output_interval=h,
            input=table,
            output=["assist_command_nm", "status", "fault_input"],
        )
        # Row 0 is the state after initialization; row k + 1 follows the step from t = k ms.
        out = [
            f"R {float(r['assist_command_nm'])!r} {int(r['status'])} {int(r['fault_input'])}"
            for r in result[1 : len(rows) + 1]
        ]
        print("\n".join(out))
    elif mode == "twins":
        h = 1e-3
        a, b = instance(md, unzipdir, "a"), instance(md, unzipdir, "b")
        first = []
        for k, row in enumerate(rows):
            a.setReal(ins, row)
            a.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
            first.append(a.getReal([vr["assist_command_nm"]])[0])
        a.reset()
        start(a)
        worst = 0.0
        for k, row in enumerate(rows):
            for s in (a, b):
                s.setReal(ins, row)
                s.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
            ya = a.getReal([vr["assist_command_nm"]])[0]
            yb = b.getReal([vr["assist_command_nm"]])[0]
            worst = max(worst, abs(ya - first[k]), abs(yb - first[k]))
        for s in (a, b):
            s.terminate()
            s.freeInstance()
        print(f"R {worst!r} {max(abs(x) for x in first)!r}")
    else:
        sys.exit(f"unknown mode {mode}")


if __name__ == "__main__":
    main()
