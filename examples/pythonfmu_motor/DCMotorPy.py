"""The DC motor of fmus/models/DCMotor as another tool would export it: pythonfmu (FMI 2.0).

    L di/dt     = V - R i - k_e omega
    J domega/dt = k_t i - b omega - tau_load
    dtheta/dt   = omega

Inputs held over a communication step; the model is linear, so a step is exact,
x(h) = exp(A h) x(0) + int_0^h exp(A s) ds B u, read off the matrix exponential of [A B; 0 0] h,
computed as the C motor computes it (scaling and squaring of a Taylor series; numpy only). The same variable names, units and defaults as DCMotor, so it drops
into the default chain. Build it with

    pythonfmu build -f examples/pythonfmu_motor/DCMotorPy.py -d examples/pythonfmu_motor
"""

import numpy as np
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real

PARAMETERS = {"R": (0.8, "Ohm"), "L": (1.2e-4, "H"), "k_t": (0.014, "N.m/A"), "k_e": (0.014, "V.s/rad"),
              "J": (4.0e-7, "kg.m2"), "b": (1.0e-6, "N.m.s/rad"),
              "i_start": (0.0, "A"), "omega_start": (0.0, "rad/s"), "theta_start": (0.0, "rad")}
STATES = {"i": "A", "omega": "rad/s", "theta": "rad", "tau_em": "N.m"}  # outputs that feed nothing through


def expm(X: np.ndarray) -> np.ndarray:
    """exp(X): Taylor to degree 18 of X / 2^s with |X / 2^s| <= 1/2 (row-sum norm), squared s times."""
    s = 0
    norm = np.abs(X).sum(axis=1).max()
    while norm > 0.5 and s < 60:
        norm, s = norm / 2, s + 1
    Y = X / 2.0**s
    E = term = np.eye(len(X))
    for n in range(1, 19):
        term = term @ Y / n
        E = E + term
    for _ in range(s):
        E = E @ E
    return E


class DCMotorPy(Fmi2Slave):
    author = "anthropomimetic-cosim"
    description = "Permanent-magnet DC motor, stepped exactly (pythonfmu twin of DCMotor)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.V = self.tau_load = 0.0
        self.register_variable(Real("V", causality=Fmi2Causality.input, start=0.0))
        self.register_variable(Real("tau_load", causality=Fmi2Causality.input, start=0.0))
        for name in (*STATES, "P_elec"):
            setattr(self, name, 0.0)
            self.register_variable(Real(name, causality=Fmi2Causality.output))
        for name, (value, _) in PARAMETERS.items():
            setattr(self, name, value)
            self.register_variable(Real(name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
                                        start=value))
        self._key = None

    def to_xml(self, model_options=dict()):
        """pythonfmu's description, with what it leaves out: the units, which outputs feed an input
        through (only P_elec = V i), and the initial unknowns."""
        root = super().to_xml(model_options)
        units = {"V": "V", "tau_load": "N.m", "P_elec": "W", **STATES, **{k: u for k, (_, u) in PARAMETERS.items()}}
        defs = root.makeelement("UnitDefinitions", {})
        for u in sorted(set(units.values())):
            defs.append(defs.makeelement("Unit", {"name": u}))
        root.insert(list(root).index(root.find("CoSimulation")) + 1, defs)
        index = {}
        for k, sv in enumerate(root.find("ModelVariables"), start=1):
            sv.find("Real").set("unit", units[sv.get("name")])
            index[sv.get("name")] = str(k)
        structure = root.find("ModelStructure")
        initial = structure.makeelement("InitialUnknowns", {})
        for u in structure.find("Outputs"):
            name = next(n for n, k in index.items() if k == u.get("index"))
            u.set("dependencies", index["V"] if name == "P_elec" else "")
            initial.append(initial.makeelement("Unknown", {"index": u.get("index")}))
        structure.append(initial)
        return root

    def exit_initialization_mode(self):
        self.i, self.omega, self.theta = self.i_start, self.omega_start, self.theta_start
        self._outputs()

    def _outputs(self):
        self.tau_em = self.k_t * self.i
        self.P_elec = self.V * self.i

    def do_step(self, current_time, step_size):
        key = (step_size, self.R, self.L, self.k_t, self.k_e, self.J, self.b)
        if key != self._key:
            h = step_size
            X = np.zeros((5, 5))
            X[0, :2], X[0, 3] = (-self.R / self.L * h, -self.k_e / self.L * h), h / self.L
            X[1, :2], X[1, 4] = (self.k_t / self.J * h, -self.b / self.J * h), -h / self.J
            X[2, 1] = h
            E = expm(X)
            self._phi, self._gam, self._key = E[:3, :3], E[:3, 3:], key
        x = self._phi @ (self.i, self.omega, self.theta) + self._gam @ (self.V, self.tau_load)
        self.i, self.omega, self.theta = (float(v) for v in x)
        self._outputs()
        return True
