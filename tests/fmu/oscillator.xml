<?xml version="1.0" encoding="UTF-8"?>
<!-- A damped oscillator with a time event (tests/fmu/oscillator.h), written for gaintune's tests. -->
<fmiModelDescription fmiVersion="2.0" modelName="oscillator" guid="{1d2b8e55-6a0c-4c65-9a5f-0c3f7b1f0002}" numberOfEventIndicators="0" generationTool="gaintune tests">
  <ModelExchange modelIdentifier="oscillator"/>
  <CoSimulation modelIdentifier="oscillator" canHandleVariableCommunicationStepSize="true"/>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="0" causality="output" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <ScalarVariable name="v" valueReference="1" causality="local" variability="continuous" initial="calculated"><Real/></ScalarVariable>
    <ScalarVariable name="omega" valueReference="2" causality="parameter" variability="tunable" initial="exact"><Real start="1" min="0.1" max="10"/></ScalarVariable>
    <ScalarVariable name="zeta" valueReference="3" causality="parameter" variability="tunable" initial="exact"><Real start="0.1" min="0" max="2"/></ScalarVariable>
    <ScalarVariable name="x0" valueReference="4" causality="parameter" variability="fixed" initial="exact"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="t_kick" valueReference="5" causality="parameter" variability="fixed" initial="exact"><Real start="1e9"/></ScalarVariable>
    <ScalarVariable name="kick" valueReference="6" causality="parameter" variability="fixed" initial="exact"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="der(x)" valueReference="7" causality="local" variability="continuous"><Real derivative="1"/></ScalarVariable>
    <ScalarVariable name="der(v)" valueReference="8" causality="local" variability="continuous"><Real derivative="2"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="1"/></Outputs>
    <Derivatives><Unknown index="8"/><Unknown index="9"/></Derivatives>
  </ModelStructure>
</fmiModelDescription>
