"""The variables mean what fmu.md says: the external reference of the controller, the extra
disturbance input and the disturbance switch of the airship, lazy outputs at a communication
point."""
from conftest import CTRL, SHIP, Fmu


def test_external_reference_is_read_only_when_selected():
    helix, ext = Fmu(CTRL, "helix").init(), Fmu(CTRL, "ext").init(reference_source=2)
    for f in (helix, ext):
        f.set(y__x=10.0, y__y=-3.0, ref__x=4.0, ref__y=-1.0, ref__dx=0.5)
    e_helix = helix.fmu.getReal(helix.refs(["err.x", "err.y"]))
    e_ext = ext.fmu.getReal(ext.refs(["err.x", "err.y"]))
    assert e_ext == [6.0, -2.0]                        # e1 = y - ref, exactly
    assert e_helix == [10.0 - 0.0, -3.0 - 500.0]      # the helix at t = 0: (0, 500)
    u1 = ext.fmu.getReal(ext.refs(["u.Fx"]))
    ext.set(ref__dx=1.5)                               # setting an input invalidates the output
    assert ext.fmu.getReal(ext.refs(["u.Fx"])) != u1
    helix.free(), ext.free()


def test_outputs_are_computed_once_per_communication_point():
    c = Fmu(CTRL, "lazy").init()
    a = c.fmu.getReal(c.refs(["u.Fx", "err.x"]))
    assert c.fmu.getReal(c.refs(["err.x", "u.Fx"])) == a[::-1]
    est0 = c.fmu.getReal(c.refs(["est.dx", "est.Dx"]))
    c.fmu.doStep(0.0, 1e-3)
    assert c.fmu.getReal(c.refs(["est.dx", "est.Dx"])) != est0  # the observer moved in the step
    c.free()


def coast(**params):
    s = Fmu(SHIP, "coast").init(**params)
    for k in range(100):
        s.fmu.doStep(k * 0.01, 0.01)
    x = s.fmu.getReal(s.refs(["x", "y", "z", "vx"]))
    s.free()
    return x


def test_disturbance_switch_and_extra_disturbance_input():
    # At rest, no input, no disturbance: neutral buoyancy keeps the airship exactly where it is.
    assert coast(u0=0.0, paper_disturbance=False) == [-40.0, 460.0, -19960.0, 0.0]
    # The paper's D(t) pushes it; an extra d input adds to it.
    still, pushed = coast(u0=0.0), Fmu(SHIP, "d").init(u0=0.0)
    pushed.set(d__x=1.0)
    for k in range(100):
        pushed.fmu.doStep(k * 0.01, 0.01)
    x = pushed.fmu.getReal(pushed.refs(["x"]))[0]
    assert still[0] > -40.0 and x - (-40.0) > 10 * (still[0] - (-40.0))  # 1 m/s2 vs 0.1 m/s2
    s = Fmu(SHIP, "bool").init()  # (getters are illegal before initialization mode)
    assert s.fmu.getBoolean([s.vr["paper_disturbance"]]) == [True]
    pushed.free(), s.free()
