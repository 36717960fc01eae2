<?xml version="1.0" encoding="UTF-8"?>
<!-- A DC motor with a voltage input (tests/fmu/dc_motor.h), written for gaintune's tests. -->
<fmiModelDescription fmiVersion="2.0" modelName="dc_motor" guid="{8c4e810f-3df3-4a00-8276-176fa3c9f001}" numberOfEventIndicators="0" generationTool="gaintune tests">
  <ModelExchange modelIdentifier="dc_motor"/>
  <CoSimulation modelIdentifier="dc_motor" canHandleVariableCommunicationStepSize="true"/>
  <DefaultExperiment startTime="0" stopTime="5" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="theta" valueReference="1" causality="output" variability="continuous" initial="exact"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="omega" valueReference="2" causality="output" variability="continuous" initial="exact"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="current" valueReference="3" causality="local" variability="continuous" initial="exact"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="J" valueReference="4" causality="parameter" variability="fixed" initial="exact"><Real start="0.01"/></ScalarVariable>
    <ScalarVariable name="b" valueReference="5" causality="parameter" variability="fixed" initial="exact"><Real start="0.1"/></ScalarVariable>
    <ScalarVariable name="K" valueReference="6" causality="parameter" variability="fixed" initial="exact"><Real start="0.01"/></ScalarVariable>
    <ScalarVariable name="R" valueReference="7" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="L" valueReference="8" causality="parameter" variability="fixed" initial="exact"><Real start="0.5"/></ScalarVariable>
    <ScalarVariable name="der(theta)" valueReference="9" causality="local" variability="continuous"><Real derivative="2"/></ScalarVariable>
    <ScalarVariable name="der(omega)" valueReference="10" causality="local" variability="continuous"><Real derivative="3"/></ScalarVariable>
    <ScalarVariable name="der(current)" valueReference="11" causality="local" variability="continuous"><Real derivative="4"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2"/><Unknown index="3"/></Outputs>
    <Derivatives><Unknown index="10"/><Unknown index="11"/><Unknown index="12"/></Derivatives>
  </ModelStructure>
</fmiModelDescription>
