<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="JointPidController" instantiationToken="{0f10e998-7626-2166-54b8-1588102d5e17}" description="Decentralised joint-space PID per motor with voltage output: feedback of q and qd, the reference&apos;s inverse kinematics as set point" author="afsmc project" version="0.1.0" generationTool="afsmc 0.1.0 (Rust FMI 3.0 export layer)" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="JointPidController" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
      <DisplayUnit name="mV" factor="1000"/>
    </Unit>
    <Unit name="V/rad">
      <BaseUnit kg="1" m="2" s="-3" A="-1" rad="-1"/>
      <DisplayUnit name="mV/rad" factor="1000"/>
    </Unit>
    <Unit name="V/(rad.s)">
      <BaseUnit kg="1" m="2" s="-4" A="-1" rad="-1"/>
      <DisplayUnit name="mV/(rad.s)" factor="1000"/>
    </Unit>
    <Unit name="V.s/rad">
      <BaseUnit kg="1" m="2" s="-2" A="-1" rad="-1"/>
      <DisplayUnit name="mV.s/rad" factor="1000"/>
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
    <Float64 name="u" valueReference="5" description="Motor voltage command for [t, t + h], clamped to u_max, per motor" causality="output" variability="continuous" initial="calculated" unit="V" displayUnit="mV" nominal="10">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Xd" valueReference="6" description="Reference position at t, per axis" causality="output" variability="continuous" initial="calculated" unit="m" displayUnit="mm">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="q_d" valueReference="7" description="Desired joint position IK(Xd) at t, per joint" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="e" valueReference="8" description="Joint error q_d - q at t, per joint" causality="output" variability="continuous" initial="calculated" unit="rad" displayUnit="deg">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Kp" valueReference="9" description="Proportional gain, per joint" causality="parameter" variability="fixed" initial="exact" unit="V/rad" displayUnit="mV/rad" min="0" start="1294.4526837468838 1390.188688729047 267.1480464">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Ki" valueReference="10" description="Integral gain, per joint" causality="parameter" variability="fixed" initial="exact" unit="V/(rad.s)" displayUnit="mV/(rad.s)" min="0" start="17259.36911662512 18535.84918305396 3561.973952">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Kd" valueReference="11" description="Derivative gain, per joint" causality="parameter" variability="fixed" initial="exact" unit="V.s/rad" displayUnit="mV.s/rad" min="0" start="25.3613170936721 27.75471721822618 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="u_max" valueReference="12" description="Command limit; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="V" displayUnit="mV" min="0" start="40"/>
    <Float64 name="d1_hat" valueReference="13" description="Nominal link 1 offset; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" start="0.5"/>
    <Float64 name="a2_hat" valueReference="14" description="Nominal link 2 length; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" start="0.5"/>
    <Float64 name="a3_hat" valueReference="15" description="Nominal link 3 length; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" min="0" start="0.5"/>
    <Float64 name="path_centre" valueReference="16" description="Centre of the closed reference path, per axis" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" start="0.5 0 0.3">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="path_amplitude" valueReference="17" description="Amplitude of the path Xd = c + (A1 cos wt, A2 sin wt, A3 sin 2wt), per axis" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" start="0.2 0.2 0.1">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="path_period" valueReference="18" description="Period 2 pi / w of the reference path; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="s" displayUnit="ms" min="0" start="10"/>
    <Float64 name="p2p_start" valueReference="19" description="Start of the quintic point-to-point move, per axis" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" start="0.7 0 0.3">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="p2p_end" valueReference="20" description="End of the quintic point-to-point move, per axis" causality="parameter" variability="fixed" initial="exact" unit="m" displayUnit="mm" start="0.4 0.2 0.4">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="p2p_t0" valueReference="21" description="Start time of the quintic move" causality="parameter" variability="fixed" initial="exact" unit="s" displayUnit="ms" start="1"/>
    <Float64 name="p2p_duration" valueReference="22" description="Duration of the quintic move; must be &gt; 0" causality="parameter" variability="fixed" initial="exact" unit="s" displayUnit="ms" min="0" start="3"/>
    <Int32 name="elbow" valueReference="23" description="Inverse-kinematics branch of q_d: 1 = elbow up, 2 = elbow down" causality="parameter" variability="fixed" initial="exact" min="1" max="2" start="1"/>
    <Int32 name="anti_windup" valueReference="24" description="1 = freeze the integrators while the command saturates, 0 = never" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="1"/>
    <Int32 name="reference" valueReference="25" description="Reference source: 1 = closed path (path_*), 2 = quintic point-to-point move (p2p_*), 3 = external (Xd_in inputs)" causality="parameter" variability="fixed" initial="exact" min="1" max="3" start="1"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="5" dependencies=""/>
    <Output valueReference="6" dependencies=""/>
    <Output valueReference="7" dependencies=""/>
    <Output valueReference="8" dependencies=""/>
    <InitialUnknown valueReference="5" dependencies="1 2 3 4 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
    <InitialUnknown valueReference="6" dependencies="1 2 3 4 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
    <InitialUnknown valueReference="7" dependencies="1 2 3 4 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
    <InitialUnknown valueReference="8" dependencies="1 2 3 4 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25"/>
  </ModelStructure>
</fmiModelDescription>
