<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="AfsmcController" instantiationToken="{1bf464d6-167a-1a61-c5be-e04d63a0f95e}" description="Decentralised adaptive fuzzy sliding-mode controller of Wang (2025): voltage output, workspace feedback (X, q, I), one fuzzy approximator per workspace axis" author="afsmc project" version="0.1.0" generationTool="afsmc 0.1.0 (Rust FMI 3.0 export layer)" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="AfsmcController" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="X" valueReference="1" description="Measured end-effector position, per axis" causality="input" variability="continuous" unit="m" displayUnit="mm" start="0.7100313465239738 0.03553118158024382 0.27751383699756144">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="q" valueReference="2" description="Measured joint position (for the Jacobian), per joint" causality="input" variability="continuous" unit="rad" displayUnit="deg" start="0.05 0.4270804751696978 -1.4607602683496184">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="I" valueReference="3" description="Measured motor current, per motor" causality="input" variability="continuous" unit="A" displayUnit="mA" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Xd_in" valueReference="4" description="External reference position (reference = 3), per axis" causality="input" variability="continuous" unit="m" displayUnit="mm" start="0.7100313465239738 0.03553118158024382 0.27751383699756144">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Xd_dot_in" valueReference="5" description="External reference velocity (reference = 3), per axis" causality="input" variability="continuous" unit="m/s" displayUnit="mm/s" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="u" valueReference="6" description="Motor voltage command for [t, t + h], clamped to u_max, per motor" causality="output" variability="continuous" initial="calculated" unit="V" displayUnit="mV" nominal="10">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Xd" valueReference="7" description="Reference position at t, per axis" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="e" valueReference="8" description="Tracking error X - Xd at t, per axis" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="S" valueReference="9" description="Sliding variable e + alpha * integral(e), per axis" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="P" valueReference="10" description="Adaptive switching bound, per axis" causality="output" variability="continuous" initial="calculated" unit="m/s" displayUnit="mm/s">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="alpha" valueReference="11" description="Sliding-surface and error gain, per axis" causality="parameter" variability="fixed" initial="exact" unit="1/s" displayUnit="1/ms" min="0" start="20 20 20">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="mu" valueReference="12" description="Fixed part of the switching gain, per axis" causality="parameter" variability="fixed" initial="exact" unit="m/s" displayUnit="mm/s" min="0" start="0.2 0.2 0.2">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="gamma" valueReference="13" description="Slope of tanh(gamma S); must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="1/m" displayUnit="1/mm" min="0" start="300"/>
    <Float64 name="gamma1" valueReference="14" description="Fuzzy adaptation rate: theta&apos; = gamma1 S xi" causality="parameter" variability="fixed" initial="exact" unit="1/s2" displayUnit="1/ms2" min="0" start="3000"/>
    <Float64 name="gamma2" valueReference="15" description="Switching-bound adaptation rate (p_law)" causality="parameter" variability="fixed" initial="exact" unit="1/s2" displayUnit="1/ms2" min="0" start="1"/>
    <Float64 name="R_hat" valueReference="16" description="Nominal armature resistance of the current feed-forward (variant 1 only), per motor" causality="parameter" variability="fixed" initial="exact" unit="Ohm" displayUnit="mOhm" min="0" start="0.5075 0.5075 0.5075">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Kb_hat" valueReference="17" description="Nominal back-EMF constant (motor side), per motor; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="V.s/rad" displayUnit="mV.s/rad" min="0" start="0.35 0.35 0.35">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="r_hat" valueReference="18" description="Nominal gear ratio (dimensionless, at most 1), per joint; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0.05 0.05 0.05">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="d1_hat" valueReference="19" description="Nominal link 1 offset; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" start="0.5"/>
    <Float64 name="a2_hat" valueReference="20" description="Nominal link 2 length; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" start="0.5"/>
    <Float64 name="a3_hat" valueReference="21" description="Nominal link 3 length; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" start="0.5"/>
    <Float64 name="u_max" valueReference="22" description="Command limit; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="V" displayUnit="mV" min="0" start="40"/>
    <Float64 name="P0" valueReference="23" description="Initial switching bound, per axis" causality="parameter" variability="fixed" initial="exact" unit="m/s" displayUnit="mm/s" min="0" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="P_max" valueReference="24" description="Upper bound of the switching bound, per axis" causality="parameter" variability="fixed" initial="exact" unit="m/s" displayUnit="mm/s" min="0" start="0.2 0.2 0.2">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="theta_max" valueReference="25" description="Bound of every fuzzy consequent (projection)" causality="parameter" variability="fixed" initial="exact" unit="m/s" displayUnit="mm/s" min="0" start="10"/>
    <Float64 name="dead_zone" valueReference="26" description="Dead zone on |S| (adaptation = 2)" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" start="0.0001"/>
    <Float64 name="sigma" valueReference="27" description="Leakage rate (adaptation = 3)" causality="parameter" variability="fixed" initial="exact" unit="1/s" displayUnit="1/ms" min="0" start="0.1"/>
    <Float64 name="fuzzy_span_e" valueReference="28" description="Outermost centre of the fuzzy sets on e; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" start="0.01"/>
    <Float64 name="fuzzy_span_S" valueReference="29" description="Outermost centre of the fuzzy sets on S; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" start="0.02"/>
    <Float64 name="path_centre" valueReference="30" description="Centre of the closed reference path, per axis" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" start="0.5 0 0.3">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="path_amplitude" valueReference="31" description="Amplitude of the path Xd = c + (A1 cos wt, A2 sin wt, A3 sin 2wt), per axis" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" start="0.2 0.2 0.1">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="path_period" valueReference="32" description="Period 2 pi / w of the reference path; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="s" displayUnit="ms" min="0" start="10"/>
    <Float64 name="p2p_start" valueReference="33" description="Start of the quintic point-to-point move, per axis" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" start="0.7 0 0.3">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="p2p_end" valueReference="34" description="End of the quintic point-to-point move, per axis" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" start="0.4 0.2 0.4">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="p2p_t0" valueReference="35" description="Start time of the quintic move" causality="parameter" variability="fixed" initial="exact" unit="s" displayUnit="ms" start="1"/>
    <Float64 name="p2p_duration" valueReference="36" description="Duration of the quintic move; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="s" displayUnit="ms" min="0" start="3"/>
    <Int32 name="variant" valueReference="37" description="1 = an extension, not in the paper: nominal current feed-forward R_hat I with the fuzzy term for the lumped uncertainty, 2 = the paper&apos;s law (eq. 21, default): no feed-forward, the fuzzy term stands in for F1" causality="parameter" variability="fixed" initial="exact" min="1" max="2" start="2"/>
    <Int32 name="adaptation" valueReference="38" description="Bounding of the adaptation: 1 = projection onto [-theta_max, theta_max] and [0, P_max], 2 = projection and a dead zone on |S|, 3 = projection and sigma-modification" causality="parameter" variability="fixed" initial="exact" min="1" max="3" start="3"/>
    <Int32 name="p_law" valueReference="39" description="Switching-bound law: 1 = P&apos; = gamma2 |S| (paper), 2 = P&apos; = gamma2 S tanh(gamma S)" causality="parameter" variability="fixed" initial="exact" min="1" max="2" start="2"/>
    <Int32 name="anti_windup" valueReference="40" description="1 = freeze the integrators while the command saturates, 0 = never" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="1"/>
    <Int32 name="reference" valueReference="41" description="Reference source: 1 = closed path (path_*), 2 = quintic point-to-point move (p2p_*), 3 = external (Xd_in inputs)" causality="parameter" variability="fixed" initial="exact" min="1" max="3" start="1"/>
    <Int32 name="fuzzy_inputs" valueReference="42" description="Inputs of each axis&apos; fuzzy approximator: 1 = (e, S), 2 = (Xd_dot, S), 3 = (Xd_dot, e), 4 = (c, S), 5 = (Xd_dot, c), where c = J(q) (r_hat/Kb_hat) I is the mapped current" causality="parameter" variability="fixed" initial="exact" min="1" max="5" start="1"/>
    <Float64 name="fuzzy_span_v" valueReference="43" description="Outermost centre of the fuzzy sets on Xd_dot; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="m/s" displayUnit="mm/s" min="0" start="0.15"/>
    <Float64 name="fuzzy_span_c" valueReference="44" description="Outermost centre of the fuzzy sets on the mapped current c; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="m/(s.Ohm)" displayUnit="mm/(s.Ohm)" min="0" start="1"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="6" dependencies=""/>
    <Output valueReference="7" dependencies=""/>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="9" dependencies=""/>
    <Output valueReference="10" dependencies=""/>
    <InitialUnknown valueReference="6" dependencies="1 2 3 4 5 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44"/>
    <InitialUnknown valueReference="7" dependencies="1 2 3 4 5 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44"/>
    <InitialUnknown valueReference="8" dependencies="1 2 3 4 5 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44"/>
    <InitialUnknown valueReference="9" dependencies="1 2 3 4 5 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44"/>
    <InitialUnknown valueReference="10" dependencies="1 2 3 4 5 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44"/>
  </ModelStructure>
</fmiModelDescription>
