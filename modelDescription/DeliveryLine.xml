<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="DeliveryLine" guid="{4770a65d-ccda-5800-939e-fdc8eb227149}" description="Delivery line: method of characteristics with Zielke unsteady friction, flow boundary at the pump end, fixed orifice to tank at the far end, pressure tap" version="0.1.0" generationTool="gearpump 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="DeliveryLine" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="Pa.s/m3">
      <BaseUnit kg="1" m="-4" s="-1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="K">
      <BaseUnit K="1"/>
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
  <DefaultExperiment startTime="0.0" stopTime="0.1" tolerance="1e-6" stepSize="0.0001"/>
  <ModelVariables>
    <ScalarVariable name="pump.Q" valueReference="1" description="Flow delivered by the pump into the line (held over a step); its value at initialisation sets the initial steady state" causality="input" variability="continuous">
      <Real unit="m3/s" displayUnit="l/min" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tank.p" valueReference="2" description="Pressure downstream of the orifice, absolute" causality="input" variability="continuous">
      <Real unit="Pa" displayUnit="bar" start="100000.0"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.T" valueReference="3" description="Fluid temperature, read at every step: density, bulk modulus (wave speed) and viscosity (friction) of the oil whose 40 deg C state are fluid.rho, fluid.mu, fluid.beta, by the default oil&apos;s laws (viscosity index 100)" causality="input" variability="continuous">
      <Real unit="K" start="313.15"/>
    </ScalarVariable>
    <ScalarVariable name="pump.p" valueReference="10" description="Pressure at the pump end, absolute" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="tap.p" valueReference="11" description="Pressure at the tap (tap.x from the pump end), absolute" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="orifice.Q" valueReference="12" description="Flow through the far-end orifice" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3/s" displayUnit="l/min"/>
    </ScalarVariable>
    <ScalarVariable name="pump.c" valueReference="13" description="TLM wave variable of the pump end over the next communication step (tlm.horizon): pump.p = pump.c + pump.Zc pump.Q" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="pump.Zc" valueReference="14" description="TLM impedance of the pump end over the next communication step: rho a / A within the wave time, the line&apos;s step response beyond" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa.s/m3"/>
    </ScalarVariable>
    <ScalarVariable name="line.a_T" valueReference="15" description="Pressure-wave speed (Korteweg) at the present fluid.T" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="line.a" valueReference="20" description="Pressure-wave speed (Korteweg) at fluid.T at initialisation" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="line.dt" valueReference="21" description="Time step of the characteristic grid, L / (reaches a), at fluid.T at initialisation" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="line.length" valueReference="100" description="Line length L, (0, 1e4] m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="line.diameter" valueReference="101" description="Inner (bore) diameter D, (0, 2] m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="line.wallThickness" valueReference="102" description="Wall thickness e (Korteweg wave speed), (0, 1] m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.002"/>
    </ScalarVariable>
    <ScalarVariable name="line.E" valueReference="103" description="Young&apos;s modulus of the wall, [1e6, 1e13] Pa" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" start="210000000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.rho" valueReference="104" description="Fluid density at 40 deg C, [500, 2000] kg/m3" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" start="851.0"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.mu" valueReference="105" description="Dynamic viscosity at 40 deg C, (0, 10] Pa.s" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa.s" start="0.03763"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.beta" valueReference="106" description="Effective bulk modulus of the fluid at 40 deg C, [1e7, 1e11] Pa" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="bar" start="1100000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="orifice.d" valueReference="107" description="Diameter of the far-end orifice, (0, line.diameter] m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.00172"/>
    </ScalarVariable>
    <ScalarVariable name="orifice.Cd" valueReference="108" description="Discharge coefficient of the far-end orifice, [0.05, 1]" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.7"/>
    </ScalarVariable>
    <ScalarVariable name="tap.x" valueReference="109" description="Distance of the pressure tap from the pump end, [0, line.length] m" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="pumpEnd.V" valueReference="110" description="Lumped volume at the pump end, [0, 1] m3: 0 for TLM coupling (the pump&apos;s outlet port is the volume), the pump&apos;s outlet-port volume for plain pressure coupling" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3" displayUnit="cm3" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="tlm.horizon" valueReference="111" description="Communication step of the master, [0, 1] s: pump.c, pump.Zc relate a flow held over the next such step to the mean pump-end pressure over it (predicted by the line); 0 = the next grid step only" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="line.reaches" valueReference="1" description="Number of reaches N of the characteristic grid, [1, 100000]" causality="parameter" variability="fixed" initial="exact">
      <Integer start="20"/>
    </ScalarVariable>
    <ScalarVariable name="tlm.jacobi" valueReference="1" description="true for a Jacobi master (every FMU steps from the previous communication point&apos;s values, e.g. libcosim): pump.Q is then the previous step&apos;s flow and the line runs one communication step behind (outputs of the previous communication point); false for a Gauss-Seidel master (the pump steps first)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies="1"/>
      <Unknown index="8" dependencies="1 3"/>
      <Unknown index="9" dependencies="3"/>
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
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
