//! The physical units of the FMUs' variables: their FMI names (as core's parameter tables write
//! them), the quantity each `<SimpleType>` is named after, and the SI base-unit exponents of
//! `<UnitDefinitions>`; the per-axis unit rows of x1, x2, accelerations and inputs.

/// Physical units of the FMUs (units go in `<UnitDefinitions>`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Unit {
    /// Dimensionless (no unit attribute).
    One,
    /// m.
    Metre,
    /// rad.
    Radian,
    /// m/s.
    MetrePerSecond,
    /// rad/s.
    RadianPerSecond,
    /// m/s2.
    MetrePerSecond2,
    /// rad/s2.
    RadianPerSecond2,
    /// N.
    Newton,
    /// N.m.
    NewtonMetre,
    /// kg.
    Kilogram,
    /// kg.m2.
    KilogramMetre2,
    /// kg/m3.
    KilogramPerMetre3,
    /// m3.
    Metre3,
    /// s.
    Second,
    /// 1/rad (aerodynamic derivatives).
    PerRadian,
    /// 1/s (gains of a rate).
    PerSecond,
    /// m/s2.5 = m/s^2 per sqrt(s): the intensity of a random walk of an acceleration
    /// (`disturbance_rate` on position).
    MetrePerSecond2p5,
    /// rad/s2.5 = rad/s^2 per sqrt(s) (`disturbance_rate` on attitude).
    RadianPerSecond2p5,
    /// m/s3.5 = m/s^3 per sqrt(s): the intensity of a random walk of an acceleration's rate
    /// (`disturbance_rate_change` on position).
    MetrePerSecond3p5,
    /// rad/s3.5 = rad/s^3 per sqrt(s) (`disturbance_rate_change` on attitude).
    RadianPerSecond3p5,
}

impl Unit {
    /// Every unit, in `<UnitDefinitions>` order.
    pub const ALL: [Unit; 19] = [
        Unit::Metre,
        Unit::Radian,
        Unit::MetrePerSecond,
        Unit::RadianPerSecond,
        Unit::MetrePerSecond2,
        Unit::RadianPerSecond2,
        Unit::Newton,
        Unit::NewtonMetre,
        Unit::Kilogram,
        Unit::KilogramMetre2,
        Unit::KilogramPerMetre3,
        Unit::Metre3,
        Unit::Second,
        Unit::PerRadian,
        Unit::PerSecond,
        Unit::MetrePerSecond2p5,
        Unit::RadianPerSecond2p5,
        Unit::MetrePerSecond3p5,
        Unit::RadianPerSecond3p5,
    ];

    /// Units of x1 (position, attitude) per axis x, y, z, phi, theta, psi.
    pub const X1: [Unit; 6] = [Unit::Metre, Unit::Metre, Unit::Metre, Unit::Radian, Unit::Radian, Unit::Radian];
    /// Units of x2 and nu (velocities) per axis.
    pub const X2: [Unit; 6] = [
        Unit::MetrePerSecond,
        Unit::MetrePerSecond,
        Unit::MetrePerSecond,
        Unit::RadianPerSecond,
        Unit::RadianPerSecond,
        Unit::RadianPerSecond,
    ];
    /// Units of accelerations (disturbances, reference accelerations) per axis.
    pub const ACCELERATION: [Unit; 6] = [
        Unit::MetrePerSecond2,
        Unit::MetrePerSecond2,
        Unit::MetrePerSecond2,
        Unit::RadianPerSecond2,
        Unit::RadianPerSecond2,
        Unit::RadianPerSecond2,
    ];
    /// Units of the inputs u (Fx, Fy, Fz, Mx, My, Mz).
    pub const INPUT: [Unit; 6] =
        [Unit::Newton, Unit::Newton, Unit::Newton, Unit::NewtonMetre, Unit::NewtonMetre, Unit::NewtonMetre];

    /// The unit of an FMI unit name as core's parameter table writes it (`1` for none).
    pub fn from_name(name: &str) -> Option<Unit> {
        if name == "1" || name.is_empty() {
            return Some(Unit::One);
        }
        Unit::ALL.into_iter().find(|u| u.name() == name)
    }

    /// The unit's FMI name ("" when dimensionless).
    pub fn name(self) -> &'static str {
        match self {
            Unit::One => "",
            Unit::Metre => "m",
            Unit::Radian => "rad",
            Unit::MetrePerSecond => "m/s",
            Unit::RadianPerSecond => "rad/s",
            Unit::MetrePerSecond2 => "m/s2",
            Unit::RadianPerSecond2 => "rad/s2",
            Unit::Newton => "N",
            Unit::NewtonMetre => "N.m",
            Unit::Kilogram => "kg",
            Unit::KilogramMetre2 => "kg.m2",
            Unit::KilogramPerMetre3 => "kg/m3",
            Unit::Metre3 => "m3",
            Unit::Second => "s",
            Unit::PerRadian => "1/rad",
            Unit::PerSecond => "1/s",
            Unit::MetrePerSecond2p5 => "m/s2.5",
            Unit::RadianPerSecond2p5 => "rad/s2.5",
            Unit::MetrePerSecond3p5 => "m/s3.5",
            Unit::RadianPerSecond3p5 => "rad/s3.5",
        }
    }

    /// The quantity, used as the name of the `<SimpleType>` that carries the unit.
    pub fn quantity(self) -> &'static str {
        match self {
            Unit::One => "",
            Unit::Metre => "Length",
            Unit::Radian => "Angle",
            Unit::MetrePerSecond => "Velocity",
            Unit::RadianPerSecond => "AngularVelocity",
            Unit::MetrePerSecond2 => "Acceleration",
            Unit::RadianPerSecond2 => "AngularAcceleration",
            Unit::Newton => "Force",
            Unit::NewtonMetre => "Torque",
            Unit::Kilogram => "Mass",
            Unit::KilogramMetre2 => "MomentOfInertia",
            Unit::KilogramPerMetre3 => "Density",
            Unit::Metre3 => "Volume",
            Unit::Second => "Time",
            Unit::PerRadian => "PerAngle",
            Unit::PerSecond => "Frequency",
            Unit::MetrePerSecond2p5 => "DisturbanceRate",
            Unit::RadianPerSecond2p5 => "AngularDisturbanceRate",
            Unit::MetrePerSecond3p5 => "DisturbanceRateChange",
            Unit::RadianPerSecond3p5 => "AngularDisturbanceRateChange",
        }
    }

    /// SI base-unit exponents (kg, m, s, rad); None where an exponent is not an integer (FMI 2's
    /// `<BaseUnit>` has integer exponents only: s^-2.5 cannot be written, so those units are
    /// declared by name alone).
    pub fn base(self) -> Option<[i32; 4]> {
        Some(match self {
            Unit::One => [0, 0, 0, 0],
            Unit::Metre => [0, 1, 0, 0],
            Unit::Radian => [0, 0, 0, 1],
            Unit::MetrePerSecond => [0, 1, -1, 0],
            Unit::RadianPerSecond => [0, 0, -1, 1],
            Unit::MetrePerSecond2 => [0, 1, -2, 0],
            Unit::RadianPerSecond2 => [0, 0, -2, 1],
            Unit::Newton => [1, 1, -2, 0],
            Unit::NewtonMetre => [1, 2, -2, 0],
            Unit::Kilogram => [1, 0, 0, 0],
            Unit::KilogramMetre2 => [1, 2, 0, 0],
            Unit::KilogramPerMetre3 => [1, -3, 0, 0],
            Unit::Metre3 => [0, 3, 0, 0],
            Unit::Second => [0, 0, 1, 0],
            Unit::PerRadian => [0, 0, 0, -1],
            Unit::PerSecond => [0, 0, -1, 0],
            Unit::MetrePerSecond2p5 | Unit::RadianPerSecond2p5 | Unit::MetrePerSecond3p5 | Unit::RadianPerSecond3p5 => {
                return None
            }
        })
    }
}
