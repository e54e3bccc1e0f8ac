<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="ComputedTorqueController" guid="{3a9c27ac-0f3b-6a98-70a8-85199c24ef4f}" description="Model-based computed-torque controller: inverse dynamics of a nominal model of the arm, its motors and friction, with joint PID feedback of q and qd; torque output" author="afsmc project" version="0.1.0" generationTool="afsmc 0.1.0 (Rust FMI 2.0 export layer)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="ComputedTorqueController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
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
    <!-- index 1 -->
    <ScalarVariable name="q[1]" valueReference="0" description="Measured joint position, joint 1" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.05"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="q[2]" valueReference="1" description="Measured joint position, joint 2" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.4270804751696978"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="q[3]" valueReference="2" description="Measured joint position, joint 3" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="-1.4607602683496184"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="qd[1]" valueReference="3" description="Measured joint velocity, joint 1" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="qd[2]" valueReference="4" description="Measured joint velocity, joint 2" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="qd[3]" valueReference="5" description="Measured joint velocity, joint 3" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="Xd_in[1]" valueReference="6" description="External reference position (reference = 3), axis 1" causality="input" variability="continuous">
      <Real unit="m" displayUnit="mm" start="0.7100313465239738"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="Xd_in[2]" valueReference="7" description="External reference position (reference = 3), axis 2" causality="input" variability="continuous">
      <Real unit="m" displayUnit="mm" start="0.03553118158024382"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="Xd_in[3]" valueReference="8" description="External reference position (reference = 3), axis 3" causality="input" variability="continuous">
      <Real unit="m" displayUnit="mm" start="0.27751383699756144"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="Xd_dot_in[1]" valueReference="9" description="External reference velocity (reference = 3), axis 1" causality="input" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s" start="0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="Xd_dot_in[2]" valueReference="10" description="External reference velocity (reference = 3), axis 2" causality="input" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s" start="0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="Xd_dot_in[3]" valueReference="11" description="External reference velocity (reference = 3), axis 3" causality="input" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s" start="0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="Xd_ddot_in[1]" valueReference="12" description="External reference acceleration (reference = 3), axis 1" causality="input" variability="continuous">
      <Real unit="m/s2" displayUnit="mm/s2" start="0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="Xd_ddot_in[2]" valueReference="13" description="External reference acceleration (reference = 3), axis 2" causality="input" variability="continuous">
      <Real unit="m/s2" displayUnit="mm/s2" start="0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="Xd_ddot_in[3]" valueReference="14" description="External reference acceleration (reference = 3), axis 3" causality="input" variability="continuous">
      <Real unit="m/s2" displayUnit="mm/s2" start="0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="tau[1]" valueReference="15" description="Joint torque command for [t, t + h], clamped to tau_max, joint 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m" displayUnit="N.mm" nominal="10"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="tau[2]" valueReference="16" description="Joint torque command for [t, t + h], clamped to tau_max, joint 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m" displayUnit="N.mm" nominal="10"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="tau[3]" valueReference="17" description="Joint torque command for [t, t + h], clamped to tau_max, joint 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m" displayUnit="N.mm" nominal="10"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="Xd[1]" valueReference="18" description="Reference position at t, axis 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="Xd[2]" valueReference="19" description="Reference position at t, axis 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="Xd[3]" valueReference="20" description="Reference position at t, axis 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="q_d[1]" valueReference="21" description="Desired joint position IK(Xd) at t, joint 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="q_d[2]" valueReference="22" description="Desired joint position IK(Xd) at t, joint 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="q_d[3]" valueReference="23" description="Desired joint position IK(Xd) at t, joint 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="e[1]" valueReference="24" description="Joint error q_d - q at t, joint 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="e[2]" valueReference="25" description="Joint error q_d - q at t, joint 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="e[3]" valueReference="26" description="Joint error q_d - q at t, joint 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="Kp[1]" valueReference="27" description="Proportional gain of the error dynamics (acceleration per rad), joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" displayUnit="1/ms2" min="0" start="4800"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="Kp[2]" valueReference="28" description="Proportional gain of the error dynamics (acceleration per rad), joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" displayUnit="1/ms2" min="0" start="4800"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="Kp[3]" valueReference="29" description="Proportional gain of the error dynamics (acceleration per rad), joint 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" displayUnit="1/ms2" min="0" start="4800"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="Kd[1]" valueReference="30" description="Derivative gain of the error dynamics, joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" displayUnit="1/ms" min="0" start="120"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="Kd[2]" valueReference="31" description="Derivative gain of the error dynamics, joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" displayUnit="1/ms" min="0" start="120"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="Kd[3]" valueReference="32" description="Derivative gain of the error dynamics, joint 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" displayUnit="1/ms" min="0" start="120"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="Ki[1]" valueReference="33" description="Integral gain of the error dynamics, joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s3" displayUnit="1/ms3" min="0" start="64000"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="Ki[2]" valueReference="34" description="Integral gain of the error dynamics, joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s3" displayUnit="1/ms3" min="0" start="64000"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="Ki[3]" valueReference="35" description="Integral gain of the error dynamics, joint 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s3" displayUnit="1/ms3" min="0" start="64000"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="tau_max[1]" valueReference="36" description="Command limit, joint 1; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" displayUnit="N.mm" min="0" start="137.9310344827586"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="tau_max[2]" valueReference="37" description="Command limit, joint 2; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" displayUnit="N.mm" min="0" start="137.9310344827586"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="tau_max[3]" valueReference="38" description="Command limit, joint 3; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" displayUnit="N.mm" min="0" start="137.9310344827586"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="d1_hat" valueReference="39" description="Nominal link 1 offset; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" start="0.5"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="a2_hat" valueReference="40" description="Nominal link 2 length; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" start="0.5"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="a3_hat" valueReference="41" description="Nominal link 3 length; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" start="0.5"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="m_hat[1]" valueReference="42" description="Nominal mass of link 1; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" displayUnit="g" min="0" start="3"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="m_hat[2]" valueReference="43" description="Nominal mass of link 2; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" displayUnit="g" min="0" start="3"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="m_hat[3]" valueReference="44" description="Nominal mass of link 3; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" displayUnit="g" min="0" start="2"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="lc_hat[1]" valueReference="45" description="Nominal centre of mass distance from joint along the link, link 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" start="0.25"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="lc_hat[2]" valueReference="46" description="Nominal centre of mass distance from joint along the link, link 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" start="0.25"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="lc_hat[3]" valueReference="47" description="Nominal centre of mass distance from joint along the link, link 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" start="0.25"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="Ixx_hat[1]" valueReference="48" description="Nominal principal inertia about x of DH frame at the centre of mass, link 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" displayUnit="g.cm2" min="0" start="0.064375"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="Ixx_hat[2]" valueReference="49" description="Nominal principal inertia about x of DH frame at the centre of mass, link 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" displayUnit="g.cm2" min="0" start="0.00375"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="Ixx_hat[3]" valueReference="50" description="Nominal principal inertia about x of DH frame at the centre of mass, link 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" displayUnit="g.cm2" min="0" start="0.0025"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="Iyy_hat[1]" valueReference="51" description="Nominal principal inertia about y of DH frame at the centre of mass, link 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" displayUnit="g.cm2" min="0" start="0.00375"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="Iyy_hat[2]" valueReference="52" description="Nominal principal inertia about y of DH frame at the centre of mass, link 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" displayUnit="g.cm2" min="0" start="0.064375"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="Iyy_hat[3]" valueReference="53" description="Nominal principal inertia about y of DH frame at the centre of mass, link 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" displayUnit="g.cm2" min="0" start="0.0429167"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="Izz_hat[1]" valueReference="54" description="Nominal principal inertia about z of DH frame at the centre of mass, link 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" displayUnit="g.cm2" min="0" start="0.064375"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="Izz_hat[2]" valueReference="55" description="Nominal principal inertia about z of DH frame at the centre of mass, link 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" displayUnit="g.cm2" min="0" start="0.064375"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="Izz_hat[3]" valueReference="56" description="Nominal principal inertia about z of DH frame at the centre of mass, link 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" displayUnit="g.cm2" min="0" start="0.0429167"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="Jm_hat[1]" valueReference="57" description="Nominal rotor inertia (motor side; the joint sees Jm_hat / r_hat^2), motor 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" displayUnit="g.cm2" min="0" start="0.00006"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="Jm_hat[2]" valueReference="58" description="Nominal rotor inertia (motor side; the joint sees Jm_hat / r_hat^2), motor 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" displayUnit="g.cm2" min="0" start="0.00006"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="Jm_hat[3]" valueReference="59" description="Nominal rotor inertia (motor side; the joint sees Jm_hat / r_hat^2), motor 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" displayUnit="g.cm2" min="0" start="0.00006"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="Bm_hat[1]" valueReference="60" description="Nominal rotor viscous damping (motor side; the joint sees Bm_hat / r_hat^2), motor 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" displayUnit="N.mm.s/rad" min="0" start="0.002"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="Bm_hat[2]" valueReference="61" description="Nominal rotor viscous damping (motor side; the joint sees Bm_hat / r_hat^2), motor 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" displayUnit="N.mm.s/rad" min="0" start="0.002"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="Bm_hat[3]" valueReference="62" description="Nominal rotor viscous damping (motor side; the joint sees Bm_hat / r_hat^2), motor 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" displayUnit="N.mm.s/rad" min="0" start="0.002"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="r_hat[1]" valueReference="63" description="Nominal gear ratio qd / thetad_m (dimensionless, at most 1), joint 1; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0.05"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="r_hat[2]" valueReference="64" description="Nominal gear ratio qd / thetad_m (dimensionless, at most 1), joint 2; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0.05"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="r_hat[3]" valueReference="65" description="Nominal gear ratio qd / thetad_m (dimensionless, at most 1), joint 3; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0.05"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="Fv_hat[1]" valueReference="66" description="Nominal viscous friction coefficient (joint side), joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" displayUnit="N.mm.s/rad" min="0" start="2"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="Fv_hat[2]" valueReference="67" description="Nominal viscous friction coefficient (joint side), joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" displayUnit="N.mm.s/rad" min="0" start="4"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="Fv_hat[3]" valueReference="68" description="Nominal viscous friction coefficient (joint side), joint 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" displayUnit="N.mm.s/rad" min="0" start="4"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="Fc_hat[1]" valueReference="69" description="Nominal Coulomb friction level (joint side), joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" displayUnit="N.mm" min="0" start="8"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="Fc_hat[2]" valueReference="70" description="Nominal Coulomb friction level (joint side), joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" displayUnit="N.mm" min="0" start="16"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="Fc_hat[3]" valueReference="71" description="Nominal Coulomb friction level (joint side), joint 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" displayUnit="N.mm" min="0" start="8"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="v_eps_hat" valueReference="72" description="Velocity scale of the nominal Coulomb term Fc_hat tanh(qd / v_eps_hat); must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="0" start="0.01"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="g_hat" valueReference="73" description="Nominal gravity along -z0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" displayUnit="mm/s2" min="0" start="9.81"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="path_centre[1]" valueReference="74" description="Centre of the closed reference path, axis 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.5"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="path_centre[2]" valueReference="75" description="Centre of the closed reference path, axis 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="path_centre[3]" valueReference="76" description="Centre of the closed reference path, axis 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.3"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="path_amplitude[1]" valueReference="77" description="Amplitude of the path Xd = c + (A1 cos wt, A2 sin wt, A3 sin 2wt), axis 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.2"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="path_amplitude[2]" valueReference="78" description="Amplitude of the path Xd = c + (A1 cos wt, A2 sin wt, A3 sin 2wt), axis 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.2"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="path_amplitude[3]" valueReference="79" description="Amplitude of the path Xd = c + (A1 cos wt, A2 sin wt, A3 sin 2wt), axis 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.1"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="path_period" valueReference="80" description="Period 2 pi / w of the reference path; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" displayUnit="ms" min="0" start="10"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="p2p_start[1]" valueReference="81" description="Start of the quintic point-to-point move, axis 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.7"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="p2p_start[2]" valueReference="82" description="Start of the quintic point-to-point move, axis 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="p2p_start[3]" valueReference="83" description="Start of the quintic point-to-point move, axis 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.3"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="p2p_end[1]" valueReference="84" description="End of the quintic point-to-point move, axis 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.4"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="p2p_end[2]" valueReference="85" description="End of the quintic point-to-point move, axis 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.2"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="p2p_end[3]" valueReference="86" description="End of the quintic point-to-point move, axis 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.4"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="p2p_t0" valueReference="87" description="Start time of the quintic move" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" displayUnit="ms" start="1"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="p2p_duration" valueReference="88" description="Duration of the quintic move; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" displayUnit="ms" min="0" start="3"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="elbow" valueReference="0" description="Inverse-kinematics branch of q_d: 1 = elbow up, 2 = elbow down" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="anti_windup" valueReference="1" description="1 = freeze the integrators while the command saturates, 0 = never" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="1"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="reference" valueReference="2" description="Reference source: 1 = closed path (path_*), 2 = quintic point-to-point move (p2p_*), 3 = external (Xd_in inputs)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="3" start="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="16" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92"/>
      <Unknown index="17" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92"/>
      <Unknown index="18" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92"/>
      <Unknown index="19" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92"/>
      <Unknown index="20" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92"/>
      <Unknown index="21" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92"/>
      <Unknown index="22" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92"/>
      <Unknown index="23" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92"/>
      <Unknown index="25" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92"/>
      <Unknown index="26" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92"/>
      <Unknown index="27" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
