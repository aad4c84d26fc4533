<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="DeliveryLine" instantiationToken="{4770a65d-ccda-5800-939e-fdc8eb227149}" description="Delivery line: method of characteristics with Zielke unsteady friction, flow boundary at the pump end, fixed orifice to tank at the far end, pressure tap" version="0.1.0" generationTool="gearpump 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="DeliveryLine" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="s" unit="s"/>
    <Float64Type name="m3/s (l/min)" unit="m3/s" displayUnit="l/min"/>
    <Float64Type name="Pa (bar)" unit="Pa" displayUnit="bar"/>
    <Float64Type name="K" unit="K"/>
    <Float64Type name="Pa.s/m3" unit="Pa.s/m3"/>
    <Float64Type name="m/s" unit="m/s"/>
    <Float64Type name="m" unit="m"/>
    <Float64Type name="Pa" unit="Pa"/>
    <Float64Type name="kg/m3" unit="kg/m3"/>
    <Float64Type name="Pa.s" unit="Pa.s"/>
    <Float64Type name="1" unit="1"/>
    <Float64Type name="m3 (cm3)" unit="m3" displayUnit="cm3"/>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Instantiation, parameters applied, tables built, revolutions"/>
    <Category name="logStatusWarning" description="Calls that returned fmi3Warning"/>
    <Category name="logStatusDiscard" description="Calls that returned fmi3Discard (a step the solver could not complete)"/>
    <Category name="logStatusError" description="Calls that returned fmi3Error (refused calls, invalid values)"/>
    <Category name="logStatusFatal" description="Calls that returned fmi3Fatal (internal errors)"/>
    <Category name="logAll" description="Every message"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="0.1" tolerance="1e-6" stepSize="0.0001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" declaredType="s"/>
    <Float64 name="pump.Q" valueReference="1" description="Flow delivered by the pump into the line (held over a step); its value at initialisation sets the initial steady state" causality="input" variability="continuous" declaredType="m3/s (l/min)" start="0.0"/>
    <Float64 name="tank.p" valueReference="2" description="Pressure downstream of the orifice, absolute" causality="input" variability="continuous" declaredType="Pa (bar)" start="100000.0"/>
    <Float64 name="fluid.T" valueReference="3" description="Fluid temperature, read at every step: density, bulk modulus (wave speed) and viscosity (friction) of the oil whose 40 deg C state are fluid.rho, fluid.mu, fluid.beta, by the default oil&apos;s laws (viscosity index 100)" causality="input" variability="continuous" declaredType="K" start="313.15"/>
    <Float64 name="pump.p" valueReference="10" description="Pressure at the pump end, absolute" causality="output" variability="continuous" initial="calculated" declaredType="Pa (bar)"/>
    <Float64 name="tap.p" valueReference="11" description="Pressure at the tap (tap.x from the pump end), absolute" causality="output" variability="continuous" initial="calculated" declaredType="Pa (bar)"/>
    <Float64 name="orifice.Q" valueReference="12" description="Flow through the far-end orifice" causality="output" variability="continuous" initial="calculated" declaredType="m3/s (l/min)"/>
    <Float64 name="pump.c" valueReference="13" description="TLM wave variable of the pump end over the next communication step (tlm.horizon): pump.p = pump.c + pump.Zc pump.Q" causality="output" variability="continuous" initial="calculated" declaredType="Pa (bar)"/>
    <Float64 name="pump.Zc" valueReference="14" description="TLM impedance of the pump end over the next communication step: rho a / A within the wave time, the line&apos;s step response beyond" causality="output" variability="continuous" initial="calculated" declaredType="Pa.s/m3"/>
    <Float64 name="line.a_T" valueReference="15" description="Pressure-wave speed (Korteweg) at the present fluid.T" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <Float64 name="line.a" valueReference="20" description="Pressure-wave speed (Korteweg) at fluid.T at initialisation" causality="calculatedParameter" variability="fixed" initial="calculated" declaredType="m/s"/>
    <Float64 name="line.dt" valueReference="21" description="Time step of the characteristic grid, L / (reaches a), at fluid.T at initialisation" causality="calculatedParameter" variability="fixed" initial="calculated" declaredType="s"/>
    <Float64 name="line.length" valueReference="100" description="Line length L, (0, 1e4] m" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="1.0"/>
    <Float64 name="line.diameter" valueReference="101" description="Inner (bore) diameter D, (0, 2] m" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.01"/>
    <Float64 name="line.wallThickness" valueReference="102" description="Wall thickness e (Korteweg wave speed), (0, 1] m" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.002"/>
    <Float64 name="line.E" valueReference="103" description="Young&apos;s modulus of the wall, [1e6, 1e13] Pa" causality="parameter" variability="fixed" initial="exact" declaredType="Pa" start="210000000000.0"/>
    <Float64 name="fluid.rho" valueReference="104" description="Fluid density at 40 deg C, [500, 2000] kg/m3" causality="parameter" variability="fixed" initial="exact" declaredType="kg/m3" start="851.0"/>
    <Float64 name="fluid.mu" valueReference="105" description="Dynamic viscosity at 40 deg C, (0, 10] Pa.s" causality="parameter" variability="fixed" initial="exact" declaredType="Pa.s" start="0.03763"/>
    <Float64 name="fluid.beta" valueReference="106" description="Effective bulk modulus of the fluid at 40 deg C, [1e7, 1e11] Pa" causality="parameter" variability="fixed" initial="exact" declaredType="Pa (bar)" start="1100000000.0"/>
    <Float64 name="orifice.d" valueReference="107" description="Diameter of the far-end orifice, (0, line.diameter] m" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.00172"/>
    <Float64 name="orifice.Cd" valueReference="108" description="Discharge coefficient of the far-end orifice, [0.05, 1]" causality="parameter" variability="fixed" initial="exact" declaredType="1" start="0.7"/>
    <Float64 name="tap.x" valueReference="109" description="Distance of the pressure tap from the pump end, [0, line.length] m" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.1"/>
    <Float64 name="pumpEnd.V" valueReference="110" description="Lumped volume at the pump end, [0, 1] m3: 0 for TLM coupling (the pump&apos;s outlet port is the volume), the pump&apos;s outlet-port volume for plain pressure coupling" causality="parameter" variability="fixed" initial="exact" declaredType="m3 (cm3)" start="0.0"/>
    <Float64 name="tlm.horizon" valueReference="111" description="Communication step of the master, [0, 1] s: pump.c, pump.Zc relate a flow held over the next such step to the mean pump-end pressure over it (predicted by the line); 0 = the next grid step only" causality="parameter" variability="fixed" initial="exact" declaredType="s" start="0.0"/>
    <UInt64 name="line.reaches" valueReference="100001" description="Number of reaches N of the characteristic grid, [1, 100000]" causality="parameter" variability="fixed" initial="exact" start="20"/>
    <Boolean name="tlm.jacobi" valueReference="200001" description="true for a Jacobi master (every FMU steps from the previous communication point&apos;s values, e.g. libcosim): pump.Q is then the previous step&apos;s flow and the line runs one communication step behind (outputs of the previous communication point); false for a Gauss-Seidel master (the pump steps first)" causality="parameter" variability="fixed" initial="exact" start="false"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="10" dependencies=""/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="12" dependencies=""/>
    <Output valueReference="13" dependencies="1"/>
    <Output valueReference="14" dependencies="1 3"/>
    <Output valueReference="15" dependencies="3"/>
    <InitialUnknown valueReference="10"/>
    <InitialUnknown valueReference="11"/>
    <InitialUnknown valueReference="12"/>
    <InitialUnknown valueReference="13"/>
    <InitialUnknown valueReference="14"/>
    <InitialUnknown valueReference="15"/>
    <InitialUnknown valueReference="20"/>
    <InitialUnknown valueReference="21"/>
  </ModelStructure>
</fmiModelDescription>
