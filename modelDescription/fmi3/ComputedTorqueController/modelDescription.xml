<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="ComputedTorqueController" instantiationToken="{61cb373b-1f7d-39e9-96cd-070b62d9dec2}" description="Model-based computed-torque controller: inverse dynamics of a nominal model of the arm, its motors and friction, with joint PID feedback of q and qd; torque output" author="afsmc project" version="0.1.0" generationTool="afsmc 0.1.0 (Rust FMI 3.0 export layer)" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="ComputedTorqueController" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="mm/s" factor="1000"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
      <DisplayUnit name="mm/s2" factor="1000"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
      <DisplayUnit name="N.mm" factor="1000"/>
    </Unit>
    <Unit name="1/s2">
      <BaseUnit s="-2"/>
      <DisplayUnit name="1/ms2" factor="0.000001"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
      <DisplayUnit name="1/ms" factor="0.001"/>
    </Unit>
    <Unit name="1/s3">
      <BaseUnit s="-3"/>
      <DisplayUnit name="1/ms3" factor="0.000000001"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
      <DisplayUnit name="g" factor="1000"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
      <DisplayUnit name="g.cm2" factor="10000000"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
      <DisplayUnit name="N.mm.s/rad" factor="1000"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000"/>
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
    <Float64 name="q" valueReference="1" description="Measured joint position, per joint" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0.05 0.4270804751696978 -1.4607602683496184">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="qd" valueReference="2" description="Measured joint velocity, per joint" causality="input" variability="continuous" unit="rad/s" displayUnit="deg/s" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Xd_in" valueReference="3" description="External reference position (reference = 3), per axis" causality="input" variability="continuous" unit="m" displayUnit="mm" start="0.7100313465239738 0.03553118158024382 0.27751383699756144">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Xd_dot_in" valueReference="4" description="External reference velocity (reference = 3), per axis" causality="input" variability="continuous" unit="m/s" displayUnit="mm/s" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Xd_ddot_in" valueReference="5" description="External reference acceleration (reference = 3), per axis" causality="input" variability="continuous" unit="m/s2" displayUnit="mm/s2" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="tau" valueReference="6" description="Joint torque command for [t, t + h], clamped to tau_max, per joint" causality="output" variability="continuous" initial="calculated" unit="N.m" displayUnit="N.mm" nominal="10">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Xd" valueReference="7" description="Reference position at t, per axis" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="q_d" valueReference="8" description="Desired joint position IK(Xd) at t, per joint" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="e" valueReference="9" description="Joint error q_d - q at t, per joint" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Kp" valueReference="10" description="Proportional gain of the error dynamics (acceleration per rad), per joint" causality="parameter" variability="fixed" initial="exact" unit="1/s2" displayUnit="1/ms2" min="0" start="4800 4800 4800">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Kd" valueReference="11" description="Derivative gain of the error dynamics, per joint" causality="parameter" variability="fixed" initial="exact" unit="1/s" displayUnit="1/ms" min="0" start="120 120 120">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Ki" valueReference="12" description="Integral gain of the error dynamics, per joint" causality="parameter" variability="fixed" initial="exact" unit="1/s3" displayUnit="1/ms3" min="0" start="64000 64000 64000">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="tau_max" valueReference="13" description="Command limit, per joint; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="N.m" displayUnit="N.mm" min="0" start="137.9310344827586 137.9310344827586 137.9310344827586">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="d1_hat" valueReference="14" description="Nominal link 1 offset; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" start="0.5"/>
    <Float64 name="a2_hat" valueReference="15" description="Nominal link 2 length; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" start="0.5"/>
    <Float64 name="a3_hat" valueReference="16" description="Nominal link 3 length; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" start="0.5"/>
    <Float64 name="m_hat" valueReference="17" description="Nominal mass of link 1, 2, 3; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="kg" displayUnit="g" min="0" start="3 3 2">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="lc_hat" valueReference="18" description="Nominal centre of mass distance from joint along the link, per link" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" start="0.25 0.25 0.25">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Ixx_hat" valueReference="19" description="Nominal principal inertia about x of DH frame at the centre of mass, per link" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" displayUnit="g.cm2" min="0" start="0.064375 0.00375 0.0025">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Iyy_hat" valueReference="20" description="Nominal principal inertia about y of DH frame at the centre of mass, per link" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" displayUnit="g.cm2" min="0" start="0.00375 0.064375 0.0429167">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Izz_hat" valueReference="21" description="Nominal principal inertia about z of DH frame at the centre of mass, per link" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" displayUnit="g.cm2" min="0" start="0.064375 0.064375 0.0429167">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Jm_hat" valueReference="22" description="Nominal rotor inertia (motor side; the joint sees Jm_hat / r_hat^2), per motor" causality="parameter" variability="fixed" initial="exact" unit="kg.m2" displayUnit="g.cm2" min="0" start="0.00006 0.00006 0.00006">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Bm_hat" valueReference="23" description="Nominal rotor viscous damping (motor side; the joint sees Bm_hat / r_hat^2), per motor" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" displayUnit="N.mm.s/rad" min="0" start="0.002 0.002 0.002">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="r_hat" valueReference="24" description="Nominal gear ratio qd / thetad_m (dimensionless, at most 1), per joint; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0.05 0.05 0.05">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Fv_hat" valueReference="25" description="Nominal viscous friction coefficient (joint side), per joint" causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" displayUnit="N.mm.s/rad" min="0" start="2 4 4">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Fc_hat" valueReference="26" description="Nominal Coulomb friction level (joint side), per joint" causality="parameter" variability="fixed" initial="exact" unit="N.m" displayUnit="N.mm" min="0" start="8 16 8">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="v_eps_hat" valueReference="27" description="Velocity scale of the nominal Coulomb term Fc_hat tanh(qd / v_eps_hat); must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="rad/s" displayUnit="deg/s" min="0" start="0.01"/>
    <Float64 name="g_hat" valueReference="28" description="Nominal gravity along -z0" causality="parameter" variability="fixed" initial="exact" unit="m/s2" displayUnit="mm/s2" min="0" start="9.81"/>
    <Float64 name="path_centre" valueReference="29" description="Centre of the closed reference path, per axis" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" start="0.5 0 0.3">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="path_amplitude" valueReference="30" description="Amplitude of the path Xd = c + (A1 cos wt, A2 sin wt, A3 sin 2wt), per axis" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" start="0.2 0.2 0.1">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="path_period" valueReference="31" description="Period 2 pi / w of the reference path; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="s" displayUnit="ms" min="0" start="10"/>
    <Float64 name="p2p_start" valueReference="32" description="Start of the quintic point-to-point move, per axis" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" start="0.7 0 0.3">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="p2p_end" valueReference="33" description="End of the quintic point-to-point move, per axis" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" start="0.4 0.2 0.4">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="p2p_t0" valueReference="34" description="Start time of the quintic move" causality="parameter" variability="fixed" initial="exact" unit="s" displayUnit="ms" start="1"/>
    <Float64 name="p2p_duration" valueReference="35" description="Duration of the quintic move; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="s" displayUnit="ms" min="0" start="3"/>
    <Int32 name="elbow" valueReference="36" description="Inverse-kinematics branch of q_d: 1 = elbow up, 2 = elbow down" causality="parameter" variability="fixed" initial="exact" min="1" max="2" start="1"/>
    <Int32 name="anti_windup" valueReference="37" description="1 = freeze the integrators while the command saturates, 0 = never" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="1"/>
    <Int32 name="reference" valueReference="38" description="Reference source: 1 = closed path (path_*), 2 = quintic point-to-point move (p2p_*), 3 = external (Xd_in inputs)" causality="parameter" variability="fixed" initial="exact" min="1" max="3" start="1"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="6" dependencies=""/>
    <Output valueReference="7" dependencies=""/>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="9" dependencies=""/>
    <InitialUnknown valueReference="6" dependencies="1 2 3 4 5 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
    <InitialUnknown valueReference="7" dependencies="1 2 3 4 5 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
    <InitialUnknown valueReference="8" dependencies="1 2 3 4 5 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
    <InitialUnknown valueReference="9" dependencies="1 2 3 4 5 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38"/>
  </ModelStructure>
</fmiModelDescription>
