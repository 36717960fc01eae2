<?xml version="1.0" encoding="UTF-8"?>
<!-- A closed loop with its PID inside (tests/fmu/pid_loop.h), written for gaintune's tests. -->
<fmiModelDescription fmiVersion="2.0" modelName="pid_loop" guid="{52f1f0aa-9b7d-4c1a-8f63-3a1de2b40003}" numberOfEventIndicators="0" generationTool="gaintune tests">
  <ModelExchange modelIdentifier="pid_loop"/>
  <CoSimulation modelIdentifier="pid_loop" canHandleVariableCommunicationStepSize="true"/>
  <DefaultExperiment startTime="0" stopTime="20" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="y" valueReference="0" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <ScalarVariable name="u" valueReference="1" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <ScalarVariable name="iae" valueReference="2" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <ScalarVariable name="kp" valueReference="3" causality="parameter" variability="tunable" initial="exact"><Real start="1" min="0" max="10"/></ScalarVariable>
    <ScalarVariable name="ki" valueReference="4" causality="parameter" variability="tunable" initial="exact"><Real start="0.5" min="0" max="10"/></ScalarVariable>
    <ScalarVariable name="kd" valueReference="5" causality="parameter" variability="tunable" initial="exact"><Real start="0.2" min="0" max="10"/></ScalarVariable>
    <ScalarVariable name="Tf" valueReference="6" causality="parameter" variability="fixed" initial="exact"><Real start="0.1"/></ScalarVariable>
    <ScalarVariable name="r" valueReference="7" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="p1" valueReference="8" causality="local" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <ScalarVariable name="I" valueReference="9" causality="local" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <ScalarVariable name="xd" valueReference="10" causality="local" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <ScalarVariable name="der(p1)" valueReference="11" causality="local" variability="continuous"><Real derivative="9"/></ScalarVariable>
    <ScalarVariable name="der(y)" valueReference="12" causality="local" variability="continuous"><Real derivative="1"/></ScalarVariable>
    <ScalarVariable name="der(I)" valueReference="13" causality="local" variability="continuous"><Real derivative="10"/></ScalarVariable>
    <ScalarVariable name="der(xd)" valueReference="14" causality="local" variability="continuous"><Real derivative="11"/></ScalarVariable>
    <ScalarVariable name="der(iae)" valueReference="15" causality="local" variability="continuous"><Real derivative="3"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="1"/><Unknown index="2"/><Unknown index="3"/></Outputs>
    <Derivatives><Unknown index="12"/><Unknown index="13"/><Unknown index="14"/><Unknown index="15"/><Unknown index="16"/></Derivatives>
  </ModelStructure>
</fmiModelDescription>
