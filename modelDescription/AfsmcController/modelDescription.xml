<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="AfsmcController" guid="{a2d3f931-4971-b8f5-0a62-9f541d154923}" description="Decentralised adaptive fuzzy sliding-mode controller of Wang (2025): voltage output, workspace feedback (X, q, I), one fuzzy approximator per workspace axis" author="afsmc project" version="0.1.0" generationTool="afsmc 0.1.0 (Rust FMI 2.0 export layer)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="AfsmcController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="A">
      <BaseUnit A="1"/>
      <DisplayUnit name="mA" factor="1000"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="mm/s" factor="1000"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
      <DisplayUnit name="mV" factor="1000"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
      <DisplayUnit name="1/ms" factor="0.001"/>
    </Unit>
    <Unit name="1/m">
      <BaseUnit m="-1"/>
      <DisplayUnit name="1/mm" factor="0.001"/>
    </Unit>
    <Unit name="1/s2">
      <BaseUnit s="-2"/>
      <DisplayUnit name="1/ms2" factor="0.000001"/>
    </Unit>
    <Unit name="Ohm">
      <BaseUnit kg="1" m="2" s="-3" A="-2"/>
      <DisplayUnit name="mOhm" factor="1000"/>
    </Unit>
    <Unit name="V.s/rad">
      <BaseUnit kg="1" m="2" s="-2" A="-1" rad="-1"/>
      <DisplayUnit name="mV.s/rad" factor="1000"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000"/>
    </Unit>
    <Unit name="m/(s.Ohm)">
      <BaseUnit kg="-1" m="-1" s="2" A="2"/>
      <DisplayUnit name="mm/(s.Ohm)" factor="1000"/>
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
    <ScalarVariable name="X[1]" valueReference="0" description="Measured end-effector position, axis 1" causality="input" variability="continuous">
      <Real unit="m" displayUnit="mm" start="0.7100313465239738"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="X[2]" valueReference="1" description="Measured end-effector position, axis 2" causality="input" variability="continuous">
      <Real unit="m" displayUnit="mm" start="0.03553118158024382"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="X[3]" valueReference="2" description="Measured end-effector position, axis 3" causality="input" variability="continuous">
      <Real unit="m" displayUnit="mm" start="0.27751383699756144"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="q[1]" valueReference="3" description="Measured joint position (for the Jacobian), joint 1" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.05"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="q[2]" valueReference="4" description="Measured joint position (for the Jacobian), joint 2" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.4270804751696978"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="q[3]" valueReference="5" description="Measured joint position (for the Jacobian), joint 3" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="-1.4607602683496184"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="I[1]" valueReference="6" description="Measured motor current, motor 1" causality="input" variability="continuous">
      <Real unit="A" displayUnit="mA" start="0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="I[2]" valueReference="7" description="Measured motor current, motor 2" causality="input" variability="continuous">
      <Real unit="A" displayUnit="mA" start="0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="I[3]" valueReference="8" description="Measured motor current, motor 3" causality="input" variability="continuous">
      <Real unit="A" displayUnit="mA" start="0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="Xd_in[1]" valueReference="9" description="External reference position (reference = 3), axis 1" causality="input" variability="continuous">
      <Real unit="m" displayUnit="mm" start="0.7100313465239738"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="Xd_in[2]" valueReference="10" description="External reference position (reference = 3), axis 2" causality="input" variability="continuous">
      <Real unit="m" displayUnit="mm" start="0.03553118158024382"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="Xd_in[3]" valueReference="11" description="External reference position (reference = 3), axis 3" causality="input" variability="continuous">
      <Real unit="m" displayUnit="mm" start="0.27751383699756144"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="Xd_dot_in[1]" valueReference="12" description="External reference velocity (reference = 3), axis 1" causality="input" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s" start="0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="Xd_dot_in[2]" valueReference="13" description="External reference velocity (reference = 3), axis 2" causality="input" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s" start="0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="Xd_dot_in[3]" valueReference="14" description="External reference velocity (reference = 3), axis 3" causality="input" variability="continuous">
      <Real unit="m/s" displayUnit="mm/s" start="0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="u[1]" valueReference="15" description="Motor voltage command for [t, t + h], clamped to u_max, motor 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="V" displayUnit="mV" nominal="10"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="u[2]" valueReference="16" description="Motor voltage command for [t, t + h], clamped to u_max, motor 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="V" displayUnit="mV" nominal="10"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="u[3]" valueReference="17" description="Motor voltage command for [t, t + h], clamped to u_max, motor 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="V" displayUnit="mV" nominal="10"/>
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
    <ScalarVariable name="e[1]" valueReference="21" description="Tracking error X - Xd at t, axis 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="e[2]" valueReference="22" description="Tracking error X - Xd at t, axis 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="e[3]" valueReference="23" description="Tracking error X - Xd at t, axis 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="S[1]" valueReference="24" description="Sliding variable e + alpha * integral(e), axis 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="S[2]" valueReference="25" description="Sliding variable e + alpha * integral(e), axis 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="S[3]" valueReference="26" description="Sliding variable e + alpha * integral(e), axis 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="P[1]" valueReference="27" description="Adaptive switching bound, axis 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="mm/s"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="P[2]" valueReference="28" description="Adaptive switching bound, axis 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="mm/s"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="P[3]" valueReference="29" description="Adaptive switching bound, axis 3" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="mm/s"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="alpha[1]" valueReference="30" description="Sliding-surface and error gain, axis 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" displayUnit="1/ms" min="0" start="20"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="alpha[2]" valueReference="31" description="Sliding-surface and error gain, axis 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" displayUnit="1/ms" min="0" start="20"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="alpha[3]" valueReference="32" description="Sliding-surface and error gain, axis 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" displayUnit="1/ms" min="0" start="20"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="mu[1]" valueReference="33" description="Fixed part of the switching gain, axis 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" displayUnit="mm/s" min="0" start="0.2"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="mu[2]" valueReference="34" description="Fixed part of the switching gain, axis 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" displayUnit="mm/s" min="0" start="0.2"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="mu[3]" valueReference="35" description="Fixed part of the switching gain, axis 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" displayUnit="mm/s" min="0" start="0.2"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="gamma" valueReference="36" description="Slope of tanh(gamma S); must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/m" displayUnit="1/mm" min="0" start="300"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="gamma1" valueReference="37" description="Fuzzy adaptation rate: theta&apos; = gamma1 S xi" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" displayUnit="1/ms2" min="0" start="3000"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="gamma2" valueReference="38" description="Switching-bound adaptation rate (p_law)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" displayUnit="1/ms2" min="0" start="1"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="R_hat[1]" valueReference="39" description="Nominal armature resistance of the current feed-forward (variant 1 only), motor 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Ohm" displayUnit="mOhm" min="0" start="0.5075"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="R_hat[2]" valueReference="40" description="Nominal armature resistance of the current feed-forward (variant 1 only), motor 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Ohm" displayUnit="mOhm" min="0" start="0.5075"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="R_hat[3]" valueReference="41" description="Nominal armature resistance of the current feed-forward (variant 1 only), motor 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Ohm" displayUnit="mOhm" min="0" start="0.5075"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="Kb_hat[1]" valueReference="42" description="Nominal back-EMF constant (motor side), motor 1; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/rad" displayUnit="mV.s/rad" min="0" start="0.35"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="Kb_hat[2]" valueReference="43" description="Nominal back-EMF constant (motor side), motor 2; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/rad" displayUnit="mV.s/rad" min="0" start="0.35"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="Kb_hat[3]" valueReference="44" description="Nominal back-EMF constant (motor side), motor 3; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/rad" displayUnit="mV.s/rad" min="0" start="0.35"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="r_hat[1]" valueReference="45" description="Nominal gear ratio (dimensionless, at most 1), joint 1; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0.05"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="r_hat[2]" valueReference="46" description="Nominal gear ratio (dimensionless, at most 1), joint 2; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0.05"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="r_hat[3]" valueReference="47" description="Nominal gear ratio (dimensionless, at most 1), joint 3; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0.05"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="d1_hat" valueReference="48" description="Nominal link 1 offset; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" start="0.5"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="a2_hat" valueReference="49" description="Nominal link 2 length; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" start="0.5"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="a3_hat" valueReference="50" description="Nominal link 3 length; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" start="0.5"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="u_max" valueReference="51" description="Command limit; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" displayUnit="mV" min="0" start="40"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="P0[1]" valueReference="52" description="Initial switching bound, axis 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" displayUnit="mm/s" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="P0[2]" valueReference="53" description="Initial switching bound, axis 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" displayUnit="mm/s" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="P0[3]" valueReference="54" description="Initial switching bound, axis 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" displayUnit="mm/s" min="0" start="0"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="P_max[1]" valueReference="55" description="Upper bound of the switching bound, axis 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" displayUnit="mm/s" min="0" start="0.2"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="P_max[2]" valueReference="56" description="Upper bound of the switching bound, axis 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" displayUnit="mm/s" min="0" start="0.2"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="P_max[3]" valueReference="57" description="Upper bound of the switching bound, axis 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" displayUnit="mm/s" min="0" start="0.2"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="theta_max" valueReference="58" description="Bound of every fuzzy consequent (projection)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" displayUnit="mm/s" min="0" start="10"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="dead_zone" valueReference="59" description="Dead zone on |S| (adaptation = 2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" start="0.0001"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="sigma" valueReference="60" description="Leakage rate (adaptation = 3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" displayUnit="1/ms" min="0" start="0.1"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="fuzzy_span_e" valueReference="61" description="Outermost centre of the fuzzy sets on e; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" start="0.01"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="fuzzy_span_S" valueReference="62" description="Outermost centre of the fuzzy sets on S; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" min="0" start="0.02"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="path_centre[1]" valueReference="63" description="Centre of the closed reference path, axis 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.5"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="path_centre[2]" valueReference="64" description="Centre of the closed reference path, axis 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="path_centre[3]" valueReference="65" description="Centre of the closed reference path, axis 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.3"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="path_amplitude[1]" valueReference="66" description="Amplitude of the path Xd = c + (A1 cos wt, A2 sin wt, A3 sin 2wt), axis 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.2"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="path_amplitude[2]" valueReference="67" description="Amplitude of the path Xd = c + (A1 cos wt, A2 sin wt, A3 sin 2wt), axis 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.2"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="path_amplitude[3]" valueReference="68" description="Amplitude of the path Xd = c + (A1 cos wt, A2 sin wt, A3 sin 2wt), axis 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.1"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="path_period" valueReference="69" description="Period 2 pi / w of the reference path; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" displayUnit="ms" min="0" start="10"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="p2p_start[1]" valueReference="70" description="Start of the quintic point-to-point move, axis 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.7"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="p2p_start[2]" valueReference="71" description="Start of the quintic point-to-point move, axis 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="p2p_start[3]" valueReference="72" description="Start of the quintic point-to-point move, axis 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.3"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="p2p_end[1]" valueReference="73" description="End of the quintic point-to-point move, axis 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.4"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="p2p_end[2]" valueReference="74" description="End of the quintic point-to-point move, axis 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.2"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="p2p_end[3]" valueReference="75" description="End of the quintic point-to-point move, axis 3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="mm" start="0.4"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="p2p_t0" valueReference="76" description="Start time of the quintic move" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" displayUnit="ms" start="1"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="p2p_duration" valueReference="77" description="Duration of the quintic move; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" displayUnit="ms" min="0" start="3"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="variant" valueReference="0" description="1 = an extension, not in the paper: nominal current feed-forward R_hat I with the fuzzy term for the lumped uncertainty, 2 = the paper&apos;s law (eq. 21, default): no feed-forward, the fuzzy term stands in for F1" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="2"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="adaptation" valueReference="1" description="Bounding of the adaptation: 1 = projection onto [-theta_max, theta_max] and [0, P_max], 2 = projection and a dead zone on |S|, 3 = projection and sigma-modification" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="3" start="3"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="p_law" valueReference="2" description="Switching-bound law: 1 = P&apos; = gamma2 |S| (paper), 2 = P&apos; = gamma2 S tanh(gamma S)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="2"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="anti_windup" valueReference="3" description="1 = freeze the integrators while the command saturates, 0 = never" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="1"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="reference" valueReference="4" description="Reference source: 1 = closed path (path_*), 2 = quintic point-to-point move (p2p_*), 3 = external (Xd_in inputs)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="3" start="1"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="fuzzy_inputs" valueReference="5" description="Inputs of each axis&apos; fuzzy approximator: 1 = (e, S), 2 = (Xd_dot, S), 3 = (Xd_dot, e), 4 = (c, S), 5 = (Xd_dot, c), where c = J(q) (r_hat/Kb_hat) I is the mapped current" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="5" start="1"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="fuzzy_span_v" valueReference="78" description="Outermost centre of the fuzzy sets on Xd_dot; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" displayUnit="mm/s" min="0" start="0.15"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="fuzzy_span_c" valueReference="79" description="Outermost centre of the fuzzy sets on the mapped current c; must be &gt; 0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/(s.Ohm)" displayUnit="mm/(s.Ohm)" min="0" start="1"/>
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
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="16" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86"/>
      <Unknown index="17" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86"/>
      <Unknown index="18" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86"/>
      <Unknown index="19" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86"/>
      <Unknown index="20" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86"/>
      <Unknown index="21" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86"/>
      <Unknown index="22" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86"/>
      <Unknown index="23" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86"/>
      <Unknown index="25" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86"/>
      <Unknown index="26" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86"/>
      <Unknown index="27" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86"/>
      <Unknown index="28" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86"/>
      <Unknown index="29" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86"/>
      <Unknown index="30" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
