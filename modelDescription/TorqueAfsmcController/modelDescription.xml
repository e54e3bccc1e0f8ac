<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="TorqueAfsmcController" guid="{fdd6a5cd-fee7-041e-abfb-46df02c0bcce}" description="Torque-based joint-space adaptive fuzzy sliding-mode baseline (a reconstruction of Ho, Wong &amp; Rad 2007 from its abstract): torque output, feedback of q and qd" author="afsmc project" version="0.1.0" generationTool="afsmc 0.1.0 (Rust FMI 2.0 export layer)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="TorqueAfsmcController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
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
    <Unit name="1/s">
      <BaseUnit s="-1"/>
      <DisplayUnit name="1/ms" factor="0.001"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
      <DisplayUnit name="N.mm.s/rad" factor="1000"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
      <DisplayUnit name="N.mm/rad" factor="1000"/>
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
    <ScalarVariable name="s[1]" valueReference="24" description="Sliding variable edot + 2 Lambda e + Lambda^2 integral(e), joint 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="s[2]" valueReference="25" description="Sliding variable edot + 2 Lambda e + Lambda^2 integral(e), joint 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="s[3]" valueReference="26" description="Sliding variable edot + 2 Lambda e + Lambda^2 integral(e), joint 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="Lambda[1]" valueReference="27" description="Bandwidth of the sliding surface, joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" displayUnit="1/ms" min="0" start="20"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="Lambda[2]" valueReference="28" description="Bandwidth of the sliding surface, joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" displayUnit="1/ms" min="0" start="20"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="Lambda[3]" valueReference="29" description="Bandwidth of the sliding surface, joint 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" displayUnit="1/ms" min="0" start="20"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="K_D[1]" valueReference="30" description="Sliding-variable feedback gain, joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" displayUnit="N.mm.s/rad" min="0" start="100"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="K_D[2]" valueReference="31" description="Sliding-variable feedback gain, joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" displayUnit="N.mm.s/rad" min="0" start="100"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="K_D[3]" valueReference="32" description="Sliding-variable feedback gain, joint 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" displayUnit="N.mm.s/rad" min="0" start="100"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="W[1]" valueReference="33" description="Robust switching gain, joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" displayUnit="N.mm" min="0" start="5"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="W[2]" valueReference="34" description="Robust switching gain, joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" displayUnit="N.mm" min="0" start="5"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="W[3]" valueReference="35" description="Robust switching gain, joint 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" displayUnit="N.mm" min="0" start="5"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="Phi[1]" valueReference="36" description="Boundary-layer width of sat(s / Phi), joint 1; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="0" start="0.05"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="Phi[2]" valueReference="37" description="Boundary-layer width of sat(s / Phi), joint 2; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="0" start="0.05"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="Phi[3]" valueReference="38" description="Boundary-layer width of sat(s / Phi), joint 3; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="0" start="0.05"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="gamma_theta[1]" valueReference="39" description="Fuzzy adaptation rate: theta&apos; = -gamma_theta s xi, joint 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" displayUnit="N.mm/rad" min="0" start="2000"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="gamma_theta[2]" valueReference="40" description="Fuzzy adaptation rate: theta&apos; = -gamma_theta s xi, joint 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" displayUnit="N.mm/rad" min="0" start="2000"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="gamma_theta[3]" valueReference="41" description="Fuzzy adaptation rate: theta&apos; = -gamma_theta s xi, joint 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" displayUnit="N.mm/rad" min="0" start="2000"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="tau_max[1]" valueReference="42" description="Command limit, joint 1; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" displayUnit="N.mm" min="0" start="137.9310344827586"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="tau_max[2]" valueReference="43" description="Command limit, joint 2; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" displayUnit="N.mm" min="0" start="137.9310344827586"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="tau_max[3]" valueReference="44" description="Command limit, joint 3; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" displayUnit="N.mm" min="0" start="137.9310344827586"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="d1_hat" valueReference="45" description="Nominal link 1 offset; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" start="0.5"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="a2_hat" valueReference="46" description="Nominal link 2 length; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" start="0.5"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="a3_hat" valueReference="47" description="Nominal link 3 length; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" start="0.5"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="theta_max" valueReference="48" description="Bound of every fuzzy consequent" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" displayUnit="N.mm" min="0" start="150"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="fuzzy_span_e" valueReference="49" description="Outermost centre of the fuzzy sets on e; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" start="0.02"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="fuzzy_span_edot" valueReference="50" description="Outermost centre of the fuzzy sets on edot; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="0" start="0.2"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="sigma" valueReference="51" description="Sigma-modification leakage rate of the fuzzy consequents (0 = none)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" displayUnit="1/ms" min="0" start="0.1"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="path_centre[1]" valueReference="52" description="Centre of the closed reference path, axis 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.5"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="path_centre[2]" valueReference="53" description="Centre of the closed reference path, axis 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="path_centre[3]" valueReference="54" description="Centre of the closed reference path, axis 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.3"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="path_amplitude[1]" valueReference="55" description="Amplitude of the path Xd = c + (A1 cos wt, A2 sin wt, A3 sin 2wt), axis 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.2"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="path_amplitude[2]" valueReference="56" description="Amplitude of the path Xd = c + (A1 cos wt, A2 sin wt, A3 sin 2wt), axis 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.2"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="path_amplitude[3]" valueReference="57" description="Amplitude of the path Xd = c + (A1 cos wt, A2 sin wt, A3 sin 2wt), axis 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.1"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="path_period" valueReference="58" description="Period 2 pi / w of the reference path; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" displayUnit="ms" min="0" start="10"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="p2p_start[1]" valueReference="59" description="Start of the quintic point-to-point move, axis 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.7"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="p2p_start[2]" valueReference="60" description="Start of the quintic point-to-point move, axis 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="p2p_start[3]" valueReference="61" description="Start of the quintic point-to-point move, axis 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.3"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="p2p_end[1]" valueReference="62" description="End of the quintic point-to-point move, axis 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.4"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="p2p_end[2]" valueReference="63" description="End of the quintic point-to-point move, axis 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.2"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="p2p_end[3]" valueReference="64" description="End of the quintic point-to-point move, axis 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.4"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="p2p_t0" valueReference="65" description="Start time of the quintic move" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" displayUnit="ms" start="1"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="p2p_duration" valueReference="66" description="Duration of the quintic move; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" displayUnit="ms" min="0" start="3"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="elbow" valueReference="0" description="Inverse-kinematics branch of q_d: 1 = elbow up (matches the plant&apos;s default), 2 = elbow down" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="anti_windup" valueReference="1" description="1 = freeze the integrators while the command saturates, 0 = never" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="1"/>
    </ScalarVariable>
    <!-- index 70 -->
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
      <Unknown index="16" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70"/>
      <Unknown index="17" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70"/>
      <Unknown index="18" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70"/>
      <Unknown index="19" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70"/>
      <Unknown index="20" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70"/>
      <Unknown index="21" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70"/>
      <Unknown index="22" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70"/>
      <Unknown index="23" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70"/>
      <Unknown index="25" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70"/>
      <Unknown index="26" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70"/>
      <Unknown index="27" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
