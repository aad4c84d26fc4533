<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="GearPump" guid="{f37151ce-bea7-5909-a743-41d5e867fe6f}" description="External gear pump, lumped parameters per tooth-space volume: gearpump reference pump (helical, 14.5 cm3/rev) (z = 12)" version="0.1.0" generationTool="gearpump 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="GearPump" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="bar" factor="1e-5"/>
    </Unit>
    <Unit name="m3/s">
      <BaseUnit m="3" s="-1"/>
      <DisplayUnit name="l/min" factor="60000.0"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
      <DisplayUnit name="cm3" factor="1000000.0"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rev/min" factor="9.549296585513721"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="Pa.s">
      <BaseUnit kg="1" m="-1" s="-1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="um" factor="1000000.0"/>
    </Unit>
    <Unit name="1/Pa">
      <BaseUnit kg="-1" m="1" s="2"/>
      <DisplayUnit name="1/bar" factor="100000.0"/>
    </Unit>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Instantiation, parameters applied, tables built, revolutions"/>
    <Category name="logStatusWarning" description="Calls that returned fmi2Warning"/>
    <Category name="logStatusDiscard" description="Calls that returned fmi2Discard (a step the solver could not complete)"/>
    <Category name="logStatusError" description="Calls that returned fmi2Error (refused calls, invalid values)"/>
    <Category name="logStatusFatal" description="Calls that returned fmi2Fatal (internal errors)"/>
    <Category name="logAll" description="Every message"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="0.2" tolerance="1e-6" stepSize="0.0001"/>
  <ModelVariables>
    <ScalarVariable name="inlet.p" valueReference="1" description="Inlet port pressure, absolute" causality="input" variability="continuous">
      <Real unit="Pa" displayUnit="bar" start="112000.0"/>
    </ScalarVariable>
    <ScalarVariable name="outlet.p" valueReference="2" description="Outlet port pressure, absolute" causality="input" variability="continuous">
      <Real unit="Pa" displayUnit="bar" start="20000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="shaft.w" valueReference="3" description="Driving-shaft speed, &gt;= 0 (reverse rotation is not modelled)" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="rev/min" start="157.08"/>
    </ScalarVariable>
    <ScalarVariable name="outlet.Q" valueReference="10" description="Delivery flow into the outlet port at the communication point" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3/s" displayUnit="l/min"/>
    </ScalarVariable>
    <ScalarVariable name="inlet.Q" valueReference="11" description="Suction flow from the inlet port at the communication point" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3/s" displayUnit="l/min"/>
    </ScalarVariable>
    <ScalarVariable name="outlet.Q_avg" valueReference="12" description="Delivery flow averaged over the last communication step" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3/s" displayUnit="l/min"/>
    </ScalarVariable>
    <ScalarVariable name="inlet.Q_avg" valueReference="13" description="Suction flow averaged over the last communication step" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3/s" displayUnit="l/min"/>
    </ScalarVariable>
    <ScalarVariable name="outlet.V" valueReference="14" description="Volume delivered since the start" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3" displayUnit="cm3"/>
    </ScalarVariable>
    <ScalarVariable name="shaft.tau" valueReference="15" description="Shaft torque (pressure and viscous friction)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="shaft.phi" valueReference="16" description="Driving-shaft angle, accumulated since the start" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="Q_mean" valueReference="20" description="Mean delivery flow of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m3/s" displayUnit="l/min"/>
    </ScalarVariable>
    <ScalarVariable name="eta_v" valueReference="21" description="Volumetric efficiency of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="flow_nonuniformity" valueReference="22" description="(max - min) / mean delivery flow over the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="p_chamber_max" valueReference="23" description="Highest chamber pressure over the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pG[1]" valueReference="1000" description="Pressure of tooth-space volume 1 of the driving gear" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pG[2]" valueReference="1001" description="Pressure of tooth-space volume 2 of the driving gear" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pG[3]" valueReference="1002" description="Pressure of tooth-space volume 3 of the driving gear" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pG[4]" valueReference="1003" description="Pressure of tooth-space volume 4 of the driving gear" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pG[5]" valueReference="1004" description="Pressure of tooth-space volume 5 of the driving gear" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pG[6]" valueReference="1005" description="Pressure of tooth-space volume 6 of the driving gear" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pG[7]" valueReference="1006" description="Pressure of tooth-space volume 7 of the driving gear" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pG[8]" valueReference="1007" description="Pressure of tooth-space volume 8 of the driving gear" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pG[9]" valueReference="1008" description="Pressure of tooth-space volume 9 of the driving gear" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pG[10]" valueReference="1009" description="Pressure of tooth-space volume 10 of the driving gear" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pG[11]" valueReference="1010" description="Pressure of tooth-space volume 11 of the driving gear" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pG[12]" valueReference="1011" description="Pressure of tooth-space volume 12 of the driving gear" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pN[1]" valueReference="2000" description="Pressure of tooth-space volume 1 of the driven gear" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pN[2]" valueReference="2001" description="Pressure of tooth-space volume 2 of the driven gear" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pN[3]" valueReference="2002" description="Pressure of tooth-space volume 3 of the driven gear" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pN[4]" valueReference="2003" description="Pressure of tooth-space volume 4 of the driven gear" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pN[5]" valueReference="2004" description="Pressure of tooth-space volume 5 of the driven gear" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pN[6]" valueReference="2005" description="Pressure of tooth-space volume 6 of the driven gear" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pN[7]" valueReference="2006" description="Pressure of tooth-space volume 7 of the driven gear" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pN[8]" valueReference="2007" description="Pressure of tooth-space volume 8 of the driven gear" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pN[9]" valueReference="2008" description="Pressure of tooth-space volume 9 of the driven gear" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pN[10]" valueReference="2009" description="Pressure of tooth-space volume 10 of the driven gear" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pN[11]" valueReference="2010" description="Pressure of tooth-space volume 11 of the driven gear" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pN[12]" valueReference="2011" description="Pressure of tooth-space volume 12 of the driven gear" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.rho" valueReference="100" description="Liquid density at atmospheric pressure" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" start="851.0"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.mu" valueReference="101" description="Dynamic viscosity at atmospheric pressure" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa.s" start="0.03763"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.beta0" valueReference="102" description="Liquid bulk modulus at zero gauge pressure" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="bar" start="1100000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.K_beta" valueReference="103" description="Bulk-modulus pressure coefficient (beta = beta0 + K_beta p)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="9.0"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.air_fraction" valueReference="104" description="Volume fraction of undissolved air at atmospheric pressure" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.p_vapour" valueReference="105" description="Vapour (saturation) pressure, absolute" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="bar" start="0.09999999999999999"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.alpha_mu" valueReference="106" description="Viscosity-pressure coefficient of the Barus law mu = mu0 exp(alpha p)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/Pa" displayUnit="1/bar" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="gap.tip" valueReference="110" description="Radial gap between tooth tips and housing bore, gears centred" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="um" start="1.9999999999999998e-5"/>
    </ScalarVariable>
    <ScalarVariable name="gap.lateral" valueReference="111" description="Axial gap between gear side faces and each wear plate" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="um" start="9.999999999999999e-6"/>
    </ScalarVariable>
    <ScalarVariable name="orifice.Cd_max" valueReference="120" description="Maximum discharge coefficient of the orifice law (Eq. 3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.7"/>
    </ScalarVariable>
    <ScalarVariable name="orifice.lambda_crit" valueReference="121" description="Critical flow number of the orifice law (Eq. 3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="1000.0"/>
    </ScalarVariable>
    <ScalarVariable name="solver.rtol" valueReference="130" description="Relative tolerance of the chamber pressures (BDF error control)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="1e-6"/>
    </ScalarVariable>
    <ScalarVariable name="solver.table_step" valueReference="131" description="Shaft-angle spacing of the surface tables" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.004363323129985824"/>
    </ScalarVariable>
    <ScalarVariable name="inputs.linear" valueReference="1" description="false: inputs are held over a communication step; true: they move linearly from their previous values to the new ones over the step (one-step lag)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="pumpFile" valueReference="1" description="Pump definition file (TOML, path or file:// URI); empty = resources/pump.toml. Must have 12 teeth like the packaged pump" causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
