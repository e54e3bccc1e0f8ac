<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="ArmPlant" instantiationToken="{ba319dee-be4f-df16-2ef0-5d03b18b989b}" description="3-DOF articulated arm driven by three PMDC motors through gears, with friction and external disturbance; voltage-driven (actuation = 1) or torque-driven (actuation = 2: ideal drive, 3: PI current loop, 4: open-loop voltage drive)" author="afsmc project" version="0.1.0" generationTool="afsmc 0.1.0 (Rust FMI 3.0 export layer)" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="ArmPlant" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="false" providesPerElementDependencies="false" needsCompletedIntegratorStep="false" providesEvaluateDiscreteStates="false"/>
  <CoSimulation modelIdentifier="ArmPlant" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
      <DisplayUnit name="mV" factor="1000"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
      <DisplayUnit name="N.mm" factor="1000"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="A">
      <BaseUnit A="1"/>
      <DisplayUnit name="mA" factor="1000"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
      <DisplayUnit name="g" factor="1000"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
      <DisplayUnit name="g.cm2" factor="10000000"/>
    </Unit>
    <Unit name="Ohm">
      <BaseUnit kg="1" m="2" s="-3" A="-2"/>
      <DisplayUnit name="mOhm" factor="1000"/>
    </Unit>
    <Unit name="H">
      <BaseUnit kg="1" m="2" s="-2" A="-2"/>
      <DisplayUnit name="mH" factor="1000"/>
    </Unit>
    <Unit name="V.s/rad">
      <BaseUnit kg="1" m="2" s="-2" A="-1" rad="-1"/>
      <DisplayUnit name="mV.s/rad" factor="1000"/>
    </Unit>
    <Unit name="N.m/A">
      <BaseUnit kg="1" m="2" s="-2" A="-1"/>
      <DisplayUnit name="mN.m/A" factor="1000"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
      <DisplayUnit name="N.mm.s/rad" factor="1000"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
      <DisplayUnit name="mm/s2" factor="1000"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
      <DisplayUnit name="kHz" factor="0.001"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
      <DisplayUnit name="deg/s2" factor="57.29577951308232"/>
    </Unit>
    <Unit name="A/s">
      <BaseUnit s="-1" A="1"/>
      <DisplayUnit name="mA/s" factor="1000"/>
    </Unit>
    <Unit name="V/s">
      <BaseUnit kg="1" m="2" s="-4" A="-1"/>
      <DisplayUnit name="mV/s" factor="1000"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="State changes: initialization, termination, reset, FMU state restored"/>
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi2Discard (refused values)"/>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi2Fatal (a caught panic)"/>
    <Category name="logAll" description="All of the above"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="u" valueReference="1" description="Motor voltage command (voltage mode; saturated at u_max by the plant), per joint" causality="input" variability="continuous" unit="V" displayUnit="mV" nominal="10" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="tau" valueReference="2" description="Joint torque command (actuation 2, saturated at tau_max; 3 and 4, through the drive), per joint" causality="input" variability="continuous" unit="N.m" displayUnit="N.mm" nominal="10" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="d_u" valueReference="3" description="External voltage disturbance added after saturation (actuation 1, 3 and 4), per motor" causality="input" variability="continuous" unit="V" displayUnit="mV" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="d_tau" valueReference="4" description="External torque disturbance added after saturation (torque mode), per joint" causality="input" variability="continuous" unit="N.m" displayUnit="N.mm" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="X" valueReference="5" description="End-effector position in the base frame, per axis" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm" nominal="0.5">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="q" valueReference="6" description="Joint position, per joint" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="qd" valueReference="7" description="Joint velocity, per joint" causality="output" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="I" valueReference="8" description="Motor current, per motor" causality="output" variability="continuous" initial="calculated" unit="A" displayUnit="mA">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="d1" valueReference="9" description="Link 1 offset along z0 (DH d1); must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" start="0.5"/>
    <Float64 name="a2" valueReference="10" description="Link 2 length (DH a2); must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" start="0.5"/>
    <Float64 name="a3" valueReference="11" description="Link 3 length (DH a3); must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" start="0.5"/>
    <Float64 name="m" valueReference="12" description="Mass of link 1, 2, 3; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="kg" displayUnit="g" min="0" start="3 3 2">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="lc" valueReference="13" description="Centre of mass distance from joint along the link, per link" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" start="0.25 0.25 0.25">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Ixx" valueReference="14" description="Principal inertia about x of DH frame at the centre of mass, per link" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" displayUnit="g.cm2" min="0" start="0.064375 0.00375 0.0025">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Iyy" valueReference="15" description="Principal inertia about y of DH frame at the centre of mass, per link" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" displayUnit="g.cm2" min="0" start="0.00375 0.064375 0.0429167">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Izz" valueReference="16" description="Principal inertia about z of DH frame at the centre of mass, per link" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" displayUnit="g.cm2" min="0" start="0.064375 0.064375 0.0429167">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="R" valueReference="17" description="Armature resistance, per motor; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="Ohm" displayUnit="mOhm" min="0" start="2.03 2.03 2.03">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="L" valueReference="18" description="Armature inductance, per motor; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="H" displayUnit="mH" min="0" start="0.003 0.003 0.003">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Kb" valueReference="19" description="Back-EMF constant (motor side), per motor; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="V.s/rad" displayUnit="mV.s/rad" min="0" start="0.35 0.35 0.35">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Km" valueReference="20" description="Torque constant (motor side), per motor; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="N.m/A" displayUnit="mN.m/A" min="0" start="0.35 0.35 0.35">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Jm" valueReference="21" description="Rotor inertia (motor side), per motor" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" displayUnit="g.cm2" min="0" start="0.00006 0.00006 0.00006">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Bm" valueReference="22" description="Rotor viscous damping (motor side), per motor" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" displayUnit="N.mm.s/rad" min="0" start="0.002 0.002 0.002">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="r" valueReference="23" description="Gear ratio qd / thetad_m (dimensionless, at most 1), per joint; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0.05 0.05 0.05">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Fv" valueReference="24" description="Viscous friction coefficient (joint side), per joint" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" displayUnit="N.mm.s/rad" min="0" start="2 4 4">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Fc" valueReference="25" description="Coulomb friction level (joint side), per joint" causality="parameter" variability="fixed" initial="exact" unit="N.m" displayUnit="N.mm" min="0" start="8 16 8">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="v_eps" valueReference="26" description="Velocity scale of the regularised Coulomb sign function; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" min="0" start="0.01"/>
    <Float64 name="g" valueReference="27" description="Gravity along -z0" causality="parameter" variability="fixed" initial="exact" unit="m/s2" displayUnit="mm/s2" min="0" start="9.81"/>
    <Float64 name="u_max" valueReference="28" description="Supply limit: the plant applies sat(u, u_max); must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="V" displayUnit="mV" min="0" start="40"/>
    <Float64 name="q0" valueReference="29" description="Initial joint position, per joint" causality="parameter" variability="fixed" initial="exact" unit="rad" displayUnit="deg" start="0.05 0.4270804751696978 -1.4607602683496184">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="qd0" valueReference="30" description="Initial joint velocity, per joint" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="I0" valueReference="31" description="Initial motor current, per motor" causality="parameter" variability="fixed" initial="exact" unit="A" displayUnit="mA" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="dist_fraction" valueReference="32" description="Peak of the built-in disturbance as a fraction of u_max (actuation 1, 3, 4) or tau_max (actuation 2), dimensionless" causality="parameter" variability="fixed" initial="exact" min="0" start="0.25"/>
    <Float64 name="rtol" valueReference="33" description="Relative error tolerance of the adaptive integrators (integrator = 2 to 5), dimensionless; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" min="0" start="0.00000001"/>
    <Float64 name="atol" valueReference="34" description="Absolute error tolerance of the adaptive integrators (integrator = 2 to 5), in the units of each state (dimensionless number); must be &gt; 0" causality="parameter" variability="fixed" initial="exact" min="0" start="0.00000001"/>
    <Float64 name="h_max" valueReference="35" description="Largest internal step of the adaptive integrator; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="s" displayUnit="ms" min="0" start="0.001"/>
    <Float64 name="tau_max" valueReference="36" description="Torque limit of the ideal drive of torque mode, (Km/r) u_max / R, per joint" causality="calculatedParameter" variability="fixed" initial="calculated" unit="N.m" displayUnit="N.mm">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="u_motor" valueReference="37" description="Voltage at the motor terminals after saturation and disturbance, at the end of the last step (actuation 2: R I + (Kb/r) qd, the voltage the reported current would need, for plotting only), per motor" causality="output" variability="continuous" initial="calculated" unit="V" displayUnit="mV">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="drive_bandwidth" valueReference="38" description="Current-loop bandwidth of the PI drive of actuation 3 (Kp = 2 pi bandwidth drive_L, Ki = 2 pi bandwidth drive_R: pole-zero cancellation), per motor; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="Hz" displayUnit="kHz" min="0" start="1000 1000 1000">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="drive_R" valueReference="39" description="The drive&apos;s nominal armature resistance (actuation 3: PI tuning; 4: the inverse model drive_R r tau / Km + Kb qd / r), per motor; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="Ohm" displayUnit="mOhm" min="0" start="2.03 2.03 2.03">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="drive_L" valueReference="40" description="The drive&apos;s nominal armature inductance (actuation 3: PI tuning), per motor; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="H" displayUnit="mH" min="0" start="0.003 0.003 0.003">
      <Dimension start="3"/>
    </Float64>
    <Int32 name="actuation" valueReference="41" description="Actuation mode: 1 = motor voltages u (the paper), 2 = joint torques tau through an ideal current drive (baseline), 3 = tau through a PI current loop per motor (I_ref = r tau / Km, saturated at u_max, back-calculation anti-windup), 4 = tau through the open-loop voltage drive drive_R r tau / Km + Kb qd / r saturated at u_max; in 1, 3 and 4 the disturbances are volts" causality="parameter" variability="fixed" initial="exact" min="1" max="4" start="1"/>
    <Int32 name="dist_profile" valueReference="42" description="Built-in disturbance: 0 = none, 1 = smooth pulses (one joint at a time, from t = 2.5 s), 2 = 0.5 Hz sinusoid on every joint" causality="parameter" variability="fixed" initial="exact" min="0" max="2" start="1"/>
    <Int32 name="friction_model" valueReference="43" description="Coulomb sign regularisation: 1 = Fc tanh(qd / v_eps), 2 = Fc clamp(qd / v_eps, -1, 1)" causality="parameter" variability="fixed" initial="exact" min="1" max="2" start="1"/>
    <Int32 name="integrator" valueReference="44" description="Integrator: 1 = RK4 with rk4_substeps fixed sub-steps, 2 = Dormand-Prince 5(4), 3 = Bogacki-Shampine 3(2), 4 = Rosenbrock-W ROS34PW2 (linearly implicit: for stiff friction, small v_eps), 5 = Tsitouras 5(4); 2 to 5 with rtol, atol, h_max" causality="parameter" variability="fixed" initial="exact" min="1" max="5" start="5"/>
    <Int32 name="rk4_substeps" valueReference="45" description="RK4 sub-steps per communication step (integrator = 1)" causality="parameter" variability="fixed" initial="exact" min="1" max="1000000" start="4"/>
    <Int32 name="max_steps" valueReference="46" description="Most internal steps of the adaptive integrator per communication step" causality="parameter" variability="fixed" initial="exact" min="1" max="1000000000" start="100000"/>
    <Float64 name="xi" valueReference="47" description="Integrator state of the PI current loop (actuation 3: R_drive I0 at the start; 0 in actuation 1 and 4, where it is a state of zero derivative), per motor" causality="local" variability="continuous" initial="calculated" unit="V" displayUnit="mV" nominal="10">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="der(q)" valueReference="48" description="Derivative of the joint position (Model Exchange; in Co-Simulation its value at the start time), per joint" causality="local" variability="continuous" initial="calculated" unit="rad/s" displayUnit="deg/s" derivative="6">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="der(qd)" valueReference="49" description="Joint acceleration (Model Exchange; in Co-Simulation its value at the start time), per joint" causality="local" variability="continuous" initial="calculated" unit="rad/s2" displayUnit="deg/s2" derivative="7">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="der(I)" valueReference="50" description="Derivative of the motor current (Model Exchange; in Co-Simulation its value at the start time), per motor" causality="local" variability="continuous" initial="calculated" unit="A/s" displayUnit="mA/s" derivative="8">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="der(xi)" valueReference="51" description="Derivative of the current loop&apos;s integrator state (Model Exchange; in Co-Simulation its value at the start time), per motor" causality="local" variability="continuous" initial="calculated" unit="V/s" displayUnit="mV/s" derivative="47">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="z_friction_above" valueReference="52" description="Event indicator qd / v_eps - 1: the saturated friction&apos;s kink at qd = v_eps (friction_model 2; 1 with the smooth tanh), dimensionless, per joint" causality="local" variability="continuous" initial="calculated">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="z_friction_below" valueReference="53" description="Event indicator qd / v_eps + 1: the saturated friction&apos;s kink at qd = -v_eps (friction_model 2; 1 with the smooth tanh), dimensionless, per joint" causality="local" variability="continuous" initial="calculated">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="z_supply_above" valueReference="54" description="Event indicator u_max - v, v the voltage before saturation (the input u in actuation 1, the drive&apos;s command in 3 and 4; 1 in actuation 2), per motor" causality="local" variability="continuous" initial="calculated" unit="V" displayUnit="mV">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="z_supply_below" valueReference="55" description="Event indicator u_max + v, v the voltage before saturation (the input u in actuation 1, the drive&apos;s command in 3 and 4; 1 in actuation 2), per motor" causality="local" variability="continuous" initial="calculated" unit="V" displayUnit="mV">
      <Dimension start="3"/>
    </Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="5" dependencies="6"/>
    <Output valueReference="6" dependencies="6"/>
    <Output valueReference="7" dependencies="7"/>
    <Output valueReference="8" dependencies="8"/>
    <Output valueReference="37" dependencies="1 2 3 7 8 47"/>
    <ContinuousStateDerivative valueReference="48" dependencies="7"/>
    <ContinuousStateDerivative valueReference="49" dependencies="6 7 8"/>
    <ContinuousStateDerivative valueReference="50" dependencies="1 2 3 7 8 47"/>
    <ContinuousStateDerivative valueReference="51" dependencies="2 7 8 47"/>
    <InitialUnknown valueReference="5" dependencies="9 10 11 29"/>
    <InitialUnknown valueReference="6" dependencies="29"/>
    <InitialUnknown valueReference="7" dependencies="30"/>
    <InitialUnknown valueReference="8" dependencies="31"/>
    <InitialUnknown valueReference="36" dependencies="17 20 23 28"/>
    <InitialUnknown valueReference="37" dependencies="17 19 23 30 31"/>
    <InitialUnknown valueReference="47"/>
    <InitialUnknown valueReference="48"/>
    <InitialUnknown valueReference="49"/>
    <InitialUnknown valueReference="50"/>
    <InitialUnknown valueReference="51"/>
    <EventIndicator valueReference="52"/>
    <EventIndicator valueReference="53"/>
    <EventIndicator valueReference="54"/>
    <EventIndicator valueReference="55"/>
  </ModelStructure>
</fmiModelDescription>
