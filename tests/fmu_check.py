"""FMPy check of a vdyn FMU (issue 5 item 7), run by tests/fmu.rs.

usage: fmu_check.py FMU INPUTS.csv STEP OUT.csv

1. fmpy.validation.validate_fmu (the checks of `fmpy validate`: XML schema, variable names,
   model structure, start values, causality/variability, units); prints every problem.
2. Simulates the FMU with FMPy's FMI 2.0 co-simulation API (fmpy.fmi2.FMU2Slave): the inputs
   of INPUTS.csv (a `t` column and model inputs by name, piecewise linear, as `vdyn sim
   --inputs` reads them), set at each communication point with their derivative over the
   step (fmi2SetRealInputDerivatives), communication step STEP (a multiple of the FMU's
   1 ms); an FMU state is taken halfway and restored, and a serialised copy is restored too:
   the rest of the run is repeated from each and must agree exactly.
3. Writes `t` and every output channel at each communication point to OUT.csv.
Exit status 0 when the FMU validates and every step succeeded.
"""

import csv
import shutil
import sys
import tempfile

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu


def read_inputs(path):
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    header = [h.split("[")[0].strip() for h in rows[0]]
    data = np.array([[float(x) for x in r] for r in rows[1:]])
    t = data[:, header.index("t")]
    return t, {h: data[:, k] for k, h in enumerate(header) if h != "t"}


def main():
    fmu_path, inputs_path, step, out_path = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4]
    problems = validate_fmu(fmu_path)
    print(f"fmpy validate: {len(problems)} problem(s)")
    for p in problems:
        print(f"  {p}")
    if problems:
        return 1

    md = read_model_description(fmu_path)
    print(f"model {md.modelName}: fmiVersion {md.fmiVersion}, "
          f"stepSize {md.defaultExperiment.stepSize}, {len(md.modelVariables)} variables")
    inputs = {v.name: v.valueReference for v in md.modelVariables if v.causality == "input"}
    outputs = [v for v in md.modelVariables if v.causality == "output"]
    out_vrs = [v.valueReference for v in outputs]
    t_in, signals = read_inputs(inputs_path)
    for name in signals:
        if name not in inputs:
            print(f"{inputs_path}: `{name}` is not an input of the FMU")
            return 1
    names = list(signals)
    vrs = [inputs[n] for n in names]

    def u(t):
        return [float(np.interp(t, t_in, signals[n])) for n in names]

    unzipdir = extract(fmu_path)
    try:
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                        modelIdentifier=md.coSimulation.modelIdentifier, instanceName="truck")
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.setReal(vrs, u(0.0))
        fmu.exitInitializationMode()
        t_end = float(t_in[-1])
        n = int(round(t_end / step))
        rows = [[0.0] + list(fmu.getReal(out_vrs))]

        def advance(k):
            t = k * step
            now, then = u(t), u((k + 1) * step)
            fmu.setReal(vrs, now)
            fmu.setRealInputDerivatives(vrs, [1] * len(vrs),
                                        [(b - a) / step for a, b in zip(now, then)])
            fmu.doStep(currentCommunicationPoint=fmu.getRealStatus(2), communicationStepSize=step)
            return [fmu.getRealStatus(2)] + list(fmu.getReal(out_vrs))

        half = n // 2
        for k in range(half):
            rows.append(advance(k))
        state = fmu.getFMUstate()
        serialized = fmu.serializeFMUstate(state)
        for k in range(half, n):
            rows.append(advance(k))
        # the same second half from the saved and from the de-serialised state
        for restore in ("state", "serialized"):
            if restore == "state":
                fmu.setFMUstate(state)
            else:
                copy = fmu.deSerializeFMUstate(serialized)
                fmu.setFMUstate(copy)
                fmu.freeFMUstate(copy)
            again = [advance(k) for k in range(half, n)]
            if again != rows[half + 1:]:
                print(f"the run restored from the {restore} FMU state differs")
                return 1
        print(f"FMU state get/set and serialisation: the second half repeats exactly")
        fmu.freeFMUstate(state)
        fmu.terminate()
        fmu.freeInstance()
    finally:
        shutil.rmtree(unzipdir, ignore_errors=True)

    with open(out_path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t"] + [v.name for v in outputs])
        for r in rows:
            w.writerow([repr(x) for x in r])
    print(f"simulated {n} steps of {step} s; wrote {out_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
