//! The electrically driven 3-DOF arm: kinematics, rigid-body dynamics,
//! motors and gears, friction, disturbances and the state-space plant.
//! Plain Rust: nothing here knows of FMI.

pub mod actuator;
pub mod dynamics;
pub mod integrator;
pub mod kinematics;
pub mod lanes;
pub mod math;
pub mod params;
pub mod plant;
pub mod trig;

pub use actuator::{tanh_via_exp, DisturbanceProfile, DriveParams};
pub use integrator::{IntegrationError, IntegratorSettings, Method, OdeSystem, StepStats};
pub use kinematics::{Elbow, Geometry, JointTrig, KinematicsError};
pub use params::{
    default_q0, default_x0, ArmParams, FrictionModel, FrictionParams, LinkParams, MotorParams,
    ParamError, ParamName, Violation,
};
pub use plant::{
    Actuation, DriveStateVector, JointState, Plant, PlantConfig, PlantInputs, PlantSnapshot,
    Tangent, CONTINUOUS_STATES, EVENT_INDICATORS,
};
