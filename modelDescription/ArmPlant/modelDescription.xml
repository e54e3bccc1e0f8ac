<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="ArmPlant" guid="{a6f466a4-55bf-c99c-8112-5888c295010d}" description="3-DOF articulated arm driven by three PMDC motors through gears, with friction and external disturbance; voltage-driven (actuation = 1) or torque-driven (actuation = 2: ideal drive, 3: PI current loop, 4: open-loop voltage drive)" author="afsmc project" version="0.1.0" generationTool="afsmc 0.1.0 (Rust FMI 2.0 export layer)" variableNamingConvention="structured" numberOfEventIndicators="12">
  <ModelExchange modelIdentifier="ArmPlant" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="ArmPlant" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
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
    <!-- index 1 -->
    <ScalarVariable name="u[1]" valueReference="0" description="Motor voltage command (voltage mode; saturated at u_max by the plant), joint 1" causality="input" variability="continuous">
      <Real unit="V" displayUnit="mV" nominal="10" start="0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="u[2]" valueReference="1" description="Motor voltage command (voltage mode; saturated at u_max by the plant), joint 2" causality="input" variability="continuous">
      <Real unit="V" displayUnit="mV" nominal="10" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="u[3]" valueReference="2" description="Motor voltage command (voltage mode; saturated at u_max by the plant), joint 3" causality="input" variability="continuous">
      <Real unit="V" displayUnit="mV" nominal="10" start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="tau[1]" valueReference="3" description="Joint torque command (actuation 2, saturated at tau_max; 3 and 4, through the drive), joint 1" causality="input" variability="continuous">
      <Real unit="N.m" displayUnit="N.mm" nominal="10" start="0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="tau[2]" valueReference="4" description="Joint torque command (actuation 2, saturated at tau_max; 3 and 4, through the drive), joint 2" causality="input" variability="continuous">
      <Real unit="N.m" displayUnit="N.mm" nominal="10" start="0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="tau[3]" valueReference="5" description="Joint torque command (actuation 2, saturated at tau_max; 3 and 4, through the drive), joint 3" causality="input" variability="continuous">
      <Real unit="N.m" displayUnit="N.mm" nominal="10" start="0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="d_u[1]" valueReference="6" description="External voltage disturbance added after saturation (actuation 1, 3 and 4), motor 1" causality="input" variability="continuous">
      <Real unit="V" displayUnit="mV" start="0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="d_u[2]" valueReference="7" description="External voltage disturbance added after saturation (actuation 1, 3 and 4), motor 2" causality="input" variability="continuous">
      <Real unit="V" displayUnit="mV" start="0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="d_u[3]" valueReference="8" description="External voltage disturbance added after saturation (actuation 1, 3 and 4), motor 3" causality="input" variability="continuous">
      <Real unit="V" displayUnit="mV" start="0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="d_tau[1]" valueReference="9" description="External torque disturbance added after saturation (torque mode), joint 1" causality="input" variability="continuous">
      <Real unit="N.m" displayUnit="N.mm" start="0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="d_tau[2]" valueReference="10" description="External torque disturbance added after saturation (torque mode), joint 2" causality="input" variability="continuous">
      <Real unit="N.m" displayUnit="N.mm" start="0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="d_tau[3]" valueReference="11" description="External torque disturbance added after saturation (torque mode), joint 3" causality="input" variability="continuous">
      <Real unit="N.m" displayUnit="N.mm" start="0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="X[1]" valueReference="12" description="End-effector position in the base frame, axis 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm" nominal="0.5"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="X[2]" valueReference="13" description="End-effector position in the base frame, axis 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm" nominal="0.5"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="X[3]" valueReference="14" description="End-effector position in the base frame, axis 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm" nominal="0.5"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="q[1]" valueReference="15" description="Joint position, joint 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="q[2]" valueReference="16" description="Joint position, joint 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="q[3]" valueReference="17" description="Joint position, joint 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="qd[1]" valueReference="18" description="Joint velocity, joint 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="qd[2]" valueReference="19" description="Joint velocity, joint 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="qd[3]" valueReference="20" description="Joint velocity, joint 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="I[1]" valueReference="21" description="Motor current, motor 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="A" displayUnit="mA"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="I[2]" valueReference="22" description="Motor current, motor 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="A" displayUnit="mA"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="I[3]" valueReference="23" description="Motor current, motor 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="A" displayUnit="mA"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="d1" valueReference="24" description="Link 1 offset along z0 (DH d1); must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" start="0.5"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="a2" valueReference="25" description="Link 2 length (DH a2); must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" start="0.5"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="a3" valueReference="26" description="Link 3 length (DH a3); must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" start="0.5"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="m[1]" valueReference="27" description="Mass of link 1; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" displayUnit="g" min="0" start="3"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="m[2]" valueReference="28" description="Mass of link 2; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" displayUnit="g" min="0" start="3"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="m[3]" valueReference="29" description="Mass of link 3; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" displayUnit="g" min="0" start="2"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="lc[1]" valueReference="30" description="Centre of mass distance from joint along the link, link 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" start="0.25"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="lc[2]" valueReference="31" description="Centre of mass distance from joint along the link, link 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" start="0.25"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="lc[3]" valueReference="32" description="Centre of mass distance from joint along the link, link 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" start="0.25"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="Ixx[1]" valueReference="33" description="Principal inertia about x of DH frame at the centre of mass, link 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" displayUnit="g.cm2" min="0" start="0.064375"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="Ixx[2]" valueReference="34" description="Principal inertia about x of DH frame at the centre of mass, link 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" displayUnit="g.cm2" min="0" start="0.00375"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="Ixx[3]" valueReference="35" description="Principal inertia about x of DH frame at the centre of mass, link 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" displayUnit="g.cm2" min="0" start="0.0025"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="Iyy[1]" valueReference="36" description="Principal inertia about y of DH frame at the centre of mass, link 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" displayUnit="g.cm2" min="0" start="0.00375"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="Iyy[2]" valueReference="37" description="Principal inertia about y of DH frame at the centre of mass, link 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" displayUnit="g.cm2" min="0" start="0.064375"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="Iyy[3]" valueReference="38" description="Principal inertia about y of DH frame at the centre of mass, link 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" displayUnit="g.cm2" min="0" start="0.0429167"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="Izz[1]" valueReference="39" description="Principal inertia about z of DH frame at the centre of mass, link 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" displayUnit="g.cm2" min="0" start="0.064375"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="Izz[2]" valueReference="40" description="Principal inertia about z of DH frame at the centre of mass, link 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" displayUnit="g.cm2" min="0" start="0.064375"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="Izz[3]" valueReference="41" description="Principal inertia about z of DH frame at the centre of mass, link 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" displayUnit="g.cm2" min="0" start="0.0429167"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="R[1]" valueReference="42" description="Armature resistance, motor 1; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Ohm" displayUnit="mOhm" min="0" start="2.03"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="R[2]" valueReference="43" description="Armature resistance, motor 2; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Ohm" displayUnit="mOhm" min="0" start="2.03"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="R[3]" valueReference="44" description="Armature resistance, motor 3; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Ohm" displayUnit="mOhm" min="0" start="2.03"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="L[1]" valueReference="45" description="Armature inductance, motor 1; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="H" displayUnit="mH" min="0" start="0.003"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="L[2]" valueReference="46" description="Armature inductance, motor 2; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="H" displayUnit="mH" min="0" start="0.003"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="L[3]" valueReference="47" description="Armature inductance, motor 3; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="H" displayUnit="mH" min="0" start="0.003"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="Kb[1]" valueReference="48" description="Back-EMF constant (motor side), motor 1; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/rad" displayUnit="mV.s/rad" min="0" start="0.35"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="Kb[2]" valueReference="49" description="Back-EMF constant (motor side), motor 2; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/rad" displayUnit="mV.s/rad" min="0" start="0.35"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="Kb[3]" valueReference="50" description="Back-EMF constant (motor side), motor 3; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/rad" displayUnit="mV.s/rad" min="0" start="0.35"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="Km[1]" valueReference="51" description="Torque constant (motor side), motor 1; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/A" displayUnit="mN.m/A" min="0" start="0.35"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="Km[2]" valueReference="52" description="Torque constant (motor side), motor 2; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/A" displayUnit="mN.m/A" min="0" start="0.35"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="Km[3]" valueReference="53" description="Torque constant (motor side), motor 3; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/A" displayUnit="mN.m/A" min="0" start="0.35"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="Jm[1]" valueReference="54" description="Rotor inertia (motor side), motor 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" displayUnit="g.cm2" min="0" start="0.00006"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="Jm[2]" valueReference="55" description="Rotor inertia (motor side), motor 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" displayUnit="g.cm2" min="0" start="0.00006"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="Jm[3]" valueReference="56" description="Rotor inertia (motor side), motor 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" displayUnit="g.cm2" min="0" start="0.00006"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="Bm[1]" valueReference="57" description="Rotor viscous damping (motor side), motor 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" displayUnit="N.mm.s/rad" min="0" start="0.002"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="Bm[2]" valueReference="58" description="Rotor viscous damping (motor side), motor 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" displayUnit="N.mm.s/rad" min="0" start="0.002"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="Bm[3]" valueReference="59" description="Rotor viscous damping (motor side), motor 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" displayUnit="N.mm.s/rad" min="0" start="0.002"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="r[1]" valueReference="60" description="Gear ratio qd / thetad_m (dimensionless, at most 1), joint 1; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0.05"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="r[2]" valueReference="61" description="Gear ratio qd / thetad_m (dimensionless, at most 1), joint 2; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0.05"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="r[3]" valueReference="62" description="Gear ratio qd / thetad_m (dimensionless, at most 1), joint 3; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0.05"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="Fv[1]" valueReference="63" description="Viscous friction coefficient (joint side), joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" displayUnit="N.mm.s/rad" min="0" start="2"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="Fv[2]" valueReference="64" description="Viscous friction coefficient (joint side), joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" displayUnit="N.mm.s/rad" min="0" start="4"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="Fv[3]" valueReference="65" description="Viscous friction coefficient (joint side), joint 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" displayUnit="N.mm.s/rad" min="0" start="4"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="Fc[1]" valueReference="66" description="Coulomb friction level (joint side), joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" displayUnit="N.mm" min="0" start="8"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="Fc[2]" valueReference="67" description="Coulomb friction level (joint side), joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" displayUnit="N.mm" min="0" start="16"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="Fc[3]" valueReference="68" description="Coulomb friction level (joint side), joint 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" displayUnit="N.mm" min="0" start="8"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="v_eps" valueReference="69" description="Velocity scale of the regularised Coulomb sign function; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="0" start="0.01"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="g" valueReference="70" description="Gravity along -z0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" displayUnit="mm/s2" min="0" start="9.81"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="u_max" valueReference="71" description="Supply limit: the plant applies sat(u, u_max); must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" displayUnit="mV" min="0" start="40"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="q0[1]" valueReference="72" description="Initial joint position, joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.05"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="q0[2]" valueReference="73" description="Initial joint position, joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.4270804751696978"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="q0[3]" valueReference="74" description="Initial joint position, joint 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="-1.4607602683496184"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="qd0[1]" valueReference="75" description="Initial joint velocity, joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="qd0[2]" valueReference="76" description="Initial joint velocity, joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="qd0[3]" valueReference="77" description="Initial joint velocity, joint 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" start="0"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="I0[1]" valueReference="78" description="Initial motor current, motor 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="A" displayUnit="mA" start="0"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="I0[2]" valueReference="79" description="Initial motor current, motor 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="A" displayUnit="mA" start="0"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="I0[3]" valueReference="80" description="Initial motor current, motor 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="A" displayUnit="mA" start="0"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="dist_fraction" valueReference="81" description="Peak of the built-in disturbance as a fraction of u_max (actuation 1, 3, 4) or tau_max (actuation 2), dimensionless" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0.25"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="rtol" valueReference="82" description="Relative error tolerance of the adaptive integrators (integrator = 2 to 5), dimensionless; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0.00000001"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="atol" valueReference="83" description="Absolute error tolerance of the adaptive integrators (integrator = 2 to 5), in the units of each state (dimensionless number); must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" start="0.00000001"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="h_max" valueReference="84" description="Largest internal step of the adaptive integrator; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" displayUnit="ms" min="0" start="0.001"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="tau_max[1]" valueReference="85" description="Torque limit of the ideal drive of torque mode, (Km/r) u_max / R, joint 1" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="N.m" displayUnit="N.mm"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="tau_max[2]" valueReference="86" description="Torque limit of the ideal drive of torque mode, (Km/r) u_max / R, joint 2" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="N.m" displayUnit="N.mm"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="tau_max[3]" valueReference="87" description="Torque limit of the ideal drive of torque mode, (Km/r) u_max / R, joint 3" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="N.m" displayUnit="N.mm"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="u_motor[1]" valueReference="88" description="Voltage at the motor terminals after saturation and disturbance, at the end of the last step (actuation 2: R I + (Kb/r) qd, the voltage the reported current would need, for plotting only), motor 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="V" displayUnit="mV"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="u_motor[2]" valueReference="89" description="Voltage at the motor terminals after saturation and disturbance, at the end of the last step (actuation 2: R I + (Kb/r) qd, the voltage the reported current would need, for plotting only), motor 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="V" displayUnit="mV"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="u_motor[3]" valueReference="90" description="Voltage at the motor terminals after saturation and disturbance, at the end of the last step (actuation 2: R I + (Kb/r) qd, the voltage the reported current would need, for plotting only), motor 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="V" displayUnit="mV"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="drive_bandwidth[1]" valueReference="91" description="Current-loop bandwidth of the PI drive of actuation 3 (Kp = 2 pi bandwidth drive_L, Ki = 2 pi bandwidth drive_R: pole-zero cancellation), motor 1; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" displayUnit="kHz" min="0" start="1000"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="drive_bandwidth[2]" valueReference="92" description="Current-loop bandwidth of the PI drive of actuation 3 (Kp = 2 pi bandwidth drive_L, Ki = 2 pi bandwidth drive_R: pole-zero cancellation), motor 2; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" displayUnit="kHz" min="0" start="1000"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="drive_bandwidth[3]" valueReference="93" description="Current-loop bandwidth of the PI drive of actuation 3 (Kp = 2 pi bandwidth drive_L, Ki = 2 pi bandwidth drive_R: pole-zero cancellation), motor 3; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" displayUnit="kHz" min="0" start="1000"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="drive_R[1]" valueReference="94" description="The drive&apos;s nominal armature resistance (actuation 3: PI tuning; 4: the inverse model drive_R r tau / Km + Kb qd / r), motor 1; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Ohm" displayUnit="mOhm" min="0" start="2.03"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="drive_R[2]" valueReference="95" description="The drive&apos;s nominal armature resistance (actuation 3: PI tuning; 4: the inverse model drive_R r tau / Km + Kb qd / r), motor 2; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Ohm" displayUnit="mOhm" min="0" start="2.03"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="drive_R[3]" valueReference="96" description="The drive&apos;s nominal armature resistance (actuation 3: PI tuning; 4: the inverse model drive_R r tau / Km + Kb qd / r), motor 3; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Ohm" displayUnit="mOhm" min="0" start="2.03"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="drive_L[1]" valueReference="97" description="The drive&apos;s nominal armature inductance (actuation 3: PI tuning), motor 1; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="H" displayUnit="mH" min="0" start="0.003"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="drive_L[2]" valueReference="98" description="The drive&apos;s nominal armature inductance (actuation 3: PI tuning), motor 2; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="H" displayUnit="mH" min="0" start="0.003"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="drive_L[3]" valueReference="99" description="The drive&apos;s nominal armature inductance (actuation 3: PI tuning), motor 3; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="H" displayUnit="mH" min="0" start="0.003"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="actuation" valueReference="0" description="Actuation mode: 1 = motor voltages u (the paper), 2 = joint torques tau through an ideal current drive (baseline), 3 = tau through a PI current loop per motor (I_ref = r tau / Km, saturated at u_max, back-calculation anti-windup), 4 = tau through the open-loop voltage drive drive_R r tau / Km + Kb qd / r saturated at u_max; in 1, 3 and 4 the disturbances are volts" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="4" start="1"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="dist_profile" valueReference="1" description="Built-in disturbance: 0 = none, 1 = smooth pulses (one joint at a time, from t = 2.5 s), 2 = 0.5 Hz sinusoid on every joint" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable name="friction_model" valueReference="2" description="Coulomb sign regularisation: 1 = Fc tanh(qd / v_eps), 2 = Fc clamp(qd / v_eps, -1, 1)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable name="integrator" valueReference="3" description="Integrator: 1 = RK4 with rk4_substeps fixed sub-steps, 2 = Dormand-Prince 5(4), 3 = Bogacki-Shampine 3(2), 4 = Rosenbrock-W ROS34PW2 (linearly implicit: for stiff friction, small v_eps), 5 = Tsitouras 5(4); 2 to 5 with rtol, atol, h_max" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="5" start="5"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable name="rk4_substeps" valueReference="4" description="RK4 sub-steps per communication step (integrator = 1)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="1000000" start="4"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable name="max_steps" valueReference="5" description="Most internal steps of the adaptive integrator per communication step" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="1000000000" start="100000"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable name="xi[1]" valueReference="100" description="Integrator state of the PI current loop (actuation 3: R_drive I0 at the start; 0 in actuation 1 and 4, where it is a state of zero derivative), motor 1" causality="local" variability="continuous" initial="calculated">
      <Real unit="V" displayUnit="mV" nominal="10"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable name="xi[2]" valueReference="101" description="Integrator state of the PI current loop (actuation 3: R_drive I0 at the start; 0 in actuation 1 and 4, where it is a state of zero derivative), motor 2" causality="local" variability="continuous" initial="calculated">
      <Real unit="V" displayUnit="mV" nominal="10"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable name="xi[3]" valueReference="102" description="Integrator state of the PI current loop (actuation 3: R_drive I0 at the start; 0 in actuation 1 and 4, where it is a state of zero derivative), motor 3" causality="local" variability="continuous" initial="calculated">
      <Real unit="V" displayUnit="mV" nominal="10"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable name="der(q[1])" valueReference="103" description="Derivative of the joint position (Model Exchange; in Co-Simulation its value at the start time), joint 1" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s" derivative="16"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable name="der(q[2])" valueReference="104" description="Derivative of the joint position (Model Exchange; in Co-Simulation its value at the start time), joint 2" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s" derivative="17"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable name="der(q[3])" valueReference="105" description="Derivative of the joint position (Model Exchange; in Co-Simulation its value at the start time), joint 3" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s" derivative="18"/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable name="der(qd[1])" valueReference="106" description="Joint acceleration (Model Exchange; in Co-Simulation its value at the start time), joint 1" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2" derivative="19"/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable name="der(qd[2])" valueReference="107" description="Joint acceleration (Model Exchange; in Co-Simulation its value at the start time), joint 2" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2" derivative="20"/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable name="der(qd[3])" valueReference="108" description="Joint acceleration (Model Exchange; in Co-Simulation its value at the start time), joint 3" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" displayUnit="deg/s2" derivative="21"/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable name="der(I[1])" valueReference="109" description="Derivative of the motor current (Model Exchange; in Co-Simulation its value at the start time), motor 1" causality="local" variability="continuous" initial="calculated">
      <Real unit="A/s" displayUnit="mA/s" derivative="22"/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable name="der(I[2])" valueReference="110" description="Derivative of the motor current (Model Exchange; in Co-Simulation its value at the start time), motor 2" causality="local" variability="continuous" initial="calculated">
      <Real unit="A/s" displayUnit="mA/s" derivative="23"/>
    </ScalarVariable>
    <!-- index 118 -->
    <ScalarVariable name="der(I[3])" valueReference="111" description="Derivative of the motor current (Model Exchange; in Co-Simulation its value at the start time), motor 3" causality="local" variability="continuous" initial="calculated">
      <Real unit="A/s" displayUnit="mA/s" derivative="24"/>
    </ScalarVariable>
    <!-- index 119 -->
    <ScalarVariable name="der(xi[1])" valueReference="112" description="Derivative of the current loop&apos;s integrator state (Model Exchange; in Co-Simulation its value at the start time), motor 1" causality="local" variability="continuous" initial="calculated">
      <Real unit="V/s" displayUnit="mV/s" derivative="107"/>
    </ScalarVariable>
    <!-- index 120 -->
    <ScalarVariable name="der(xi[2])" valueReference="113" description="Derivative of the current loop&apos;s integrator state (Model Exchange; in Co-Simulation its value at the start time), motor 2" causality="local" variability="continuous" initial="calculated">
      <Real unit="V/s" displayUnit="mV/s" derivative="108"/>
    </ScalarVariable>
    <!-- index 121 -->
    <ScalarVariable name="der(xi[3])" valueReference="114" description="Derivative of the current loop&apos;s integrator state (Model Exchange; in Co-Simulation its value at the start time), motor 3" causality="local" variability="continuous" initial="calculated">
      <Real unit="V/s" displayUnit="mV/s" derivative="109"/>
    </ScalarVariable>
    <!-- index 122 -->
    <ScalarVariable name="z_friction_above[1]" valueReference="115" description="Event indicator qd / v_eps - 1: the saturated friction&apos;s kink at qd = v_eps (friction_model 2; 1 with the smooth tanh), dimensionless, joint 1" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 123 -->
    <ScalarVariable name="z_friction_above[2]" valueReference="116" description="Event indicator qd / v_eps - 1: the saturated friction&apos;s kink at qd = v_eps (friction_model 2; 1 with the smooth tanh), dimensionless, joint 2" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 124 -->
    <ScalarVariable name="z_friction_above[3]" valueReference="117" description="Event indicator qd / v_eps - 1: the saturated friction&apos;s kink at qd = v_eps (friction_model 2; 1 with the smooth tanh), dimensionless, joint 3" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 125 -->
    <ScalarVariable name="z_friction_below[1]" valueReference="118" description="Event indicator qd / v_eps + 1: the saturated friction&apos;s kink at qd = -v_eps (friction_model 2; 1 with the smooth tanh), dimensionless, joint 1" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 126 -->
    <ScalarVariable name="z_friction_below[2]" valueReference="119" description="Event indicator qd / v_eps + 1: the saturated friction&apos;s kink at qd = -v_eps (friction_model 2; 1 with the smooth tanh), dimensionless, joint 2" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 127 -->
    <ScalarVariable name="z_friction_below[3]" valueReference="120" description="Event indicator qd / v_eps + 1: the saturated friction&apos;s kink at qd = -v_eps (friction_model 2; 1 with the smooth tanh), dimensionless, joint 3" causality="local" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 128 -->
    <ScalarVariable name="z_supply_above[1]" valueReference="121" description="Event indicator u_max - v, v the voltage before saturation (the input u in actuation 1, the drive&apos;s command in 3 and 4; 1 in actuation 2), motor 1" causality="local" variability="continuous" initial="calculated">
      <Real unit="V" displayUnit="mV"/>
    </ScalarVariable>
    <!-- index 129 -->
    <ScalarVariable name="z_supply_above[2]" valueReference="122" description="Event indicator u_max - v, v the voltage before saturation (the input u in actuation 1, the drive&apos;s command in 3 and 4; 1 in actuation 2), motor 2" causality="local" variability="continuous" initial="calculated">
      <Real unit="V" displayUnit="mV"/>
    </ScalarVariable>
    <!-- index 130 -->
    <ScalarVariable name="z_supply_above[3]" valueReference="123" description="Event indicator u_max - v, v the voltage before saturation (the input u in actuation 1, the drive&apos;s command in 3 and 4; 1 in actuation 2), motor 3" causality="local" variability="continuous" initial="calculated">
      <Real unit="V" displayUnit="mV"/>
    </ScalarVariable>
    <!-- index 131 -->
    <ScalarVariable name="z_supply_below[1]" valueReference="124" description="Event indicator u_max + v, v the voltage before saturation (the input u in actuation 1, the drive&apos;s command in 3 and 4; 1 in actuation 2), motor 1" causality="local" variability="continuous" initial="calculated">
      <Real unit="V" displayUnit="mV"/>
    </ScalarVariable>
    <!-- index 132 -->
    <ScalarVariable name="z_supply_below[2]" valueReference="125" description="Event indicator u_max + v, v the voltage before saturation (the input u in actuation 1, the drive&apos;s command in 3 and 4; 1 in actuation 2), motor 2" causality="local" variability="continuous" initial="calculated">
      <Real unit="V" displayUnit="mV"/>
    </ScalarVariable>
    <!-- index 133 -->
    <ScalarVariable name="z_supply_below[3]" valueReference="126" description="Event indicator u_max + v, v the voltage before saturation (the input u in actuation 1, the drive&apos;s command in 3 and 4; 1 in actuation 2), motor 3" causality="local" variability="continuous" initial="calculated">
      <Real unit="V" displayUnit="mV"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="13" dependencies="16 17 18"/>
      <Unknown index="14" dependencies="16 17 18"/>
      <Unknown index="15" dependencies="16 17 18"/>
      <Unknown index="16" dependencies="16"/>
      <Unknown index="17" dependencies="17"/>
      <Unknown index="18" dependencies="18"/>
      <Unknown index="19" dependencies="19"/>
      <Unknown index="20" dependencies="20"/>
      <Unknown index="21" dependencies="21"/>
      <Unknown index="22" dependencies="22"/>
      <Unknown index="23" dependencies="23"/>
      <Unknown index="24" dependencies="24"/>
      <Unknown index="89" dependencies="1 4 7 19 22 107"/>
      <Unknown index="90" dependencies="2 5 8 20 23 108"/>
      <Unknown index="91" dependencies="3 6 9 21 24 109"/>
    </Outputs>
    <Derivatives>
      <Unknown index="110" dependencies="19"/>
      <Unknown index="111" dependencies="20"/>
      <Unknown index="112" dependencies="21"/>
      <Unknown index="113" dependencies="17 18 19 20 21 22"/>
      <Unknown index="114" dependencies="17 18 19 20 21 23 24"/>
      <Unknown index="115" dependencies="17 18 19 20 21 23 24"/>
      <Unknown index="116" dependencies="1 4 7 19 22 107"/>
      <Unknown index="117" dependencies="2 5 8 20 23 108"/>
      <Unknown index="118" dependencies="3 6 9 21 24 109"/>
      <Unknown index="119" dependencies="4 19 22 107"/>
      <Unknown index="120" dependencies="5 20 23 108"/>
      <Unknown index="121" dependencies="6 21 24 109"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="13" dependencies="25 26 27 73 74 75"/>
      <Unknown index="14" dependencies="25 26 27 73 74 75"/>
      <Unknown index="15" dependencies="25 26 27 73 74 75"/>
      <Unknown index="16" dependencies="73"/>
      <Unknown index="17" dependencies="74"/>
      <Unknown index="18" dependencies="75"/>
      <Unknown index="19" dependencies="76"/>
      <Unknown index="20" dependencies="77"/>
      <Unknown index="21" dependencies="78"/>
      <Unknown index="22" dependencies="79"/>
      <Unknown index="23" dependencies="80"/>
      <Unknown index="24" dependencies="81"/>
      <Unknown index="86" dependencies="43 52 61 72"/>
      <Unknown index="87" dependencies="44 53 62 72"/>
      <Unknown index="88" dependencies="45 54 63 72"/>
      <Unknown index="89" dependencies="43 49 61 76 79"/>
      <Unknown index="90" dependencies="44 50 62 77 80"/>
      <Unknown index="91" dependencies="45 51 63 78 81"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
      <Unknown index="115"/>
      <Unknown index="116"/>
      <Unknown index="117"/>
      <Unknown index="118"/>
      <Unknown index="119"/>
      <Unknown index="120"/>
      <Unknown index="121"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
