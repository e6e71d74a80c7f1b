"""Bad numbers at run time on a vdyn FMU in FMPy (issue 11 item 5), run by tests/fmu.rs.

usage: fmu_bad_numbers.py FMU

Through FMPy's FMI 2.0 co-simulation API, with a logger that keeps the FMU's messages:
1. a NaN steering angle and an infinite drive torque (fmi2SetReal) are refused with fmi2Error
   and a message naming the input; nothing is applied;
2. a body mass set to -1 and to 0 (tunable parameter) is refused with fmi2Error and a message
   naming the body; the parameter keeps its value; the FMU steps on;
3. a tyre scaling factor that makes the tyre forces overflow: fmi2DoStep returns fmi2Error
   with a message naming the coordinate, the last successful time and the outputs are the last
   good step's (finite), and after fmi2SetFMUstate to a saved state the FMU steps again.
Exit status 0 when every check held.
"""

import math
import shutil
import sys

from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (FMU2Slave, defaultCallbacks, fmi2CallbackFunctions,
                       fmi2CallbackLoggerTYPE)

messages = []
failures = []


def logger(env, name, status, category, message):
    messages.append(message.decode("utf-8", "replace"))


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what)
    if not condition:
        failures.append(what)


def refused(call, *needles):
    """`call` raises FMICallException (fmi2Error) and the last message holds every needle."""
    before = len(messages)
    try:
        call()
    except FMICallException:
        message = messages[-1] if len(messages) > before else ""
        return all(n in message for n in needles), message
    return False, "(no error)"


def main():
    fmu_path = sys.argv[1]
    md = read_model_description(fmu_path)
    variables = {v.name: v for v in md.modelVariables}
    inputs = [v for v in md.modelVariables if v.causality == "input"]
    outputs = [v.valueReference for v in md.modelVariables if v.causality == "output"]
    steering = variables["steering_wheel_angle"].valueReference
    torque = next(v for v in inputs if "torque" in v.name or v.name.startswith("drive"))
    mass = next(v for v in md.modelVariables if v.causality == "parameter" and v.name.startswith("mass_"))
    lmuy = next(v for v in md.modelVariables if v.name.endswith("_lmuy"))
    step = float(md.defaultExperiment.stepSize) * 5

    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(logger)
    callbacks.allocateMemory = defaultCallbacks.allocateMemory
    callbacks.freeMemory = defaultCallbacks.freeMemory

    unzipdir = extract(fmu_path)
    try:
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir,
                        modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bad")
        fmu.instantiate(callbacks=callbacks)
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()

        def advance(n):
            for _ in range(n):
                fmu.doStep(currentCommunicationPoint=fmu.getRealStatus(2), communicationStepSize=step)

        advance(20)
        ok, message = refused(lambda: fmu.setReal([steering], [float("nan")]),
                              "`steering_wheel_angle`", "not finite")
        check(ok, f"a NaN steering angle is refused by name: {message}")
        ok, message = refused(lambda: fmu.setReal([torque.valueReference], [float("inf")]),
                              f"`{torque.name}`", "not finite")
        check(ok, f"an infinite {torque.name} is refused by name: {message}")
        check(fmu.getReal([steering]) == [0.0], "the steering angle keeps its value")
        m0 = fmu.getReal([mass.valueReference])[0]
        for bad in (-1.0, 0.0):
            ok, message = refused(lambda: fmu.setReal([mass.valueReference], [bad]),
                                  "body `", "mass is not positive")
            check(ok, f"{mass.name} = {bad} is refused naming the body: {message}")
        check(fmu.getReal([mass.valueReference]) == [m0], f"{mass.name} keeps {m0}")
        advance(10)
        check(all(math.isfinite(y) for y in fmu.getReal(outputs)), "the FMU steps on, finite")

        saved = fmu.getFMUstate()
        t_good = fmu.getRealStatus(2)
        fmu.setReal([lmuy.valueReference], [1e308])
        try:
            advance(1)
            blew_up = False
        except FMICallException:
            blew_up = True
        message = messages[-1] if messages else ""
        check(blew_up and "failed (status" in message and "last good step" in message,
              f"{lmuy.name} = 1e308: fmi2DoStep is an error naming what failed: {message}")
        t_last = fmu.getRealStatus(2)
        check(t_good <= t_last < t_good + step, f"the last successful time {t_last} (from {t_good})")
        check(all(math.isfinite(y) for y in fmu.getReal(outputs)), "the outputs stay finite")
        fmu.setFMUstate(saved)
        advance(10)
        check(all(math.isfinite(y) for y in fmu.getReal(outputs)),
              "after fmi2SetFMUstate the FMU steps again")
        fmu.freeFMUstate(saved)
        fmu.terminate()
        fmu.freeInstance()
    finally:
        shutil.rmtree(unzipdir, ignore_errors=True)
    print(f"bad numbers: {len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
