<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="GearPump" guid="{3a054c27-8c32-55fb-aaf2-e3d65bb672eb}" description="External gear pump, lumped parameters per tooth-space volume: gearpump reference pump (helical, 14.5 cm3/rev nominal) (z = 12; nominal displacement 14.50 cm3/rev by the single-flank formula; in dual-flank contact the chambers carry more, the output `displacement`, against which eta_v is taken)" version="0.1.0" generationTool="gearpump 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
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
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="Pa.s/m3">
      <BaseUnit kg="1" m="-4" s="-1"/>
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
    <ScalarVariable name="outlet.c" valueReference="4" description="TLM wave variable of the line at the outlet (used when outlet.tlm): p_port = c + Zc Q" causality="input" variability="continuous">
      <Real unit="Pa" displayUnit="bar" start="20000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="outlet.Zc" valueReference="5" description="TLM characteristic impedance of the line at the outlet (used when outlet.tlm), &gt; 0" causality="input" variability="continuous">
      <Real unit="Pa.s/m3" start="12000000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.T" valueReference="6" description="Fluid temperature, reached at the end of each step on a straight line from the previous value (a one-step lag): viscosity, density and bulk modulus follow (no heat balance of the pump is modelled)" causality="input" variability="continuous">
      <Real unit="K" start="313.15"/>
    </ScalarVariable>
    <ScalarVariable name="outlet.Q" valueReference="10" description="Delivery flow into the outlet port at the communication point: volume delivered since the latest table sample at least one table step (solver.table_step of rotation) back, over that time (robust to the solver tolerance; the orifice flow itself with the shaft stopped)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3/s" displayUnit="l/min"/>
    </ScalarVariable>
    <ScalarVariable name="inlet.Q" valueReference="11" description="Suction flow from the inlet port at the communication point: volume sucked since the latest table sample at least one table step back, over that time" causality="output" variability="continuous" initial="calculated">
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
    <ScalarVariable name="shaft.tau" valueReference="15" description="Shaft torque (pressure, gap, bearing and teeth-contact friction, Eq. 12-13)" causality="output" variability="continuous" initial="calculated">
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
    <ScalarVariable name="G.F_x" valueReference="30" description="Net radial force on the driving gear G, x component (fixed frame: x along the line of centres from G to N, y towards the outlet), at the communication point: pressure, friction and contact (Eq. 67-68); the load its two journal bearings carry together" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="G.F_y" valueReference="31" description="Net radial force on the driving gear G, y component (fixed frame: x along the line of centres from G to N, y towards the outlet), at the communication point: pressure, friction and contact (Eq. 67-68); the load its two journal bearings carry together" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="G.F_z" valueReference="34" description="Net axial force on the driving gear G at the communication point (Eq. 69), + towards the rear plate; 0 for spur gears" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="N.F_x" valueReference="32" description="Net radial force on the driven gear N, x component (fixed frame: x along the line of centres from G to N, y towards the outlet), at the communication point: pressure, friction and contact (Eq. 67-68); the load its two journal bearings carry together" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="N.F_y" valueReference="33" description="Net radial force on the driven gear N, y component (fixed frame: x along the line of centres from G to N, y towards the outlet), at the communication point: pressure, friction and contact (Eq. 67-68); the load its two journal bearings carry together" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="N.F_z" valueReference="35" description="Net axial force on the driven gear N at the communication point (Eq. 69), + towards the rear plate; 0 for spur gears" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="contact.F" valueReference="36" description="Teeth contact force along the transverse line of action at the communication point (Eq. 63), positive when G drives N" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="shaft.tau_pressure" valueReference="37" description="Pressure part of the shaft torque at the communication point (Eq. 12-13; shaft.tau minus the friction of the gaps)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="G.centre.x" valueReference="38" description="Offset of the driving gear G&apos;s centre from its bore centre, x component (fixed frame: x along the line of centres from G to N, y towards the outlet); 0 with fixed centres (micromotion = false)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <ScalarVariable name="G.centre.y" valueReference="39" description="Offset of the driving gear G&apos;s centre from its bore centre, y component (fixed frame: x along the line of centres from G to N, y towards the outlet); 0 with fixed centres (micromotion = false)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <ScalarVariable name="N.centre.x" valueReference="40" description="Offset of the driven gear N&apos;s centre from its bore centre, x component (fixed frame: x along the line of centres from G to N, y towards the outlet); 0 with fixed centres (micromotion = false)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <ScalarVariable name="N.centre.y" valueReference="41" description="Offset of the driven gear N&apos;s centre from its bore centre, y component (fixed frame: x along the line of centres from G to N, y towards the outlet); 0 with fixed centres (micromotion = false)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <ScalarVariable name="tau_mean" valueReference="50" description="Mean shaft torque (Eq. 12-13: pressure, gap, bearing and teeth-contact friction; neglected: churning, gear inertia), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_pressure_mean" valueReference="51" description="Mean pressure part of the shaft torque, of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_friction_mean" valueReference="52" description="Mean gap-friction part of the shaft torque (tip, side and radial gaps, Eq. 29-41), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_bearing_mean" valueReference="80" description="Mean journal-bearing friction part of the shaft torque (M_bear of Eq. 12, four bearings, Reynolds film), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_mesh_mean" valueReference="81" description="Mean teeth-contact friction part of the shaft torque (M_EHL of Eq. 12, Benedict-Kelley friction coefficient), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="eta_hm" valueReference="53" description="Hydromechanical efficiency (p_out - p_in) D / (2 pi tau_mean), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="eta_total" valueReference="54" description="Total efficiency (p_out - p_in) Q_mean / (tau_mean omega), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="contact.F_mean" valueReference="55" description="Mean teeth contact force along the line of action (Eq. 63), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="Q_suction_mean" valueReference="56" description="Mean suction flow, of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m3/s" displayUnit="l/min"/>
    </ScalarVariable>
    <ScalarVariable name="p_chamber_min" valueReference="57" description="Lowest chamber pressure, of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="mass_balance_error" valueReference="58" description="Mass balance (m_in - m_out - m_drain - change of stored mass) / m_out, of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="gas_fraction_max" valueReference="24" description="Largest volume fraction of released gas (dissolved gas out of solution below its saturation pressure, with the vapour in its bubbles) of any chamber, of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="dp_suction_mean" valueReference="90" description="Mean pressure loss of the suction between the inlet port and the chambers: the power dissipated in the openings that join them (port and inlet-side grooves, Eq. 2-5) over the flow through them, of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <ScalarVariable name="gas_release_span" valueReference="25" description="Longest shaft-angle span over which one chamber holds released gas, of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="displacement" valueReference="59" description="Displacement per revolution carried by the chambers (surface tables; theoretical flow = displacement * shaft.w / (2 pi), the reference of eta_v)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m3" displayUnit="cm3"/>
    </ScalarVariable>
    <ScalarVariable name="displacement_nominal" valueReference="89" description="Nominal displacement of the single-flank formula 2 pi b (r_a^2 - r_w^2 - p_bt^2/12), the catalogue figure; smaller than `displacement` in dual-flank contact, whose chambers also carry the pocket behind the second contact" causality="output" variability="discrete" initial="calculated">
      <Real unit="m3" displayUnit="cm3"/>
    </ScalarVariable>
    <ScalarVariable name="G.bearing.F" valueReference="60" description="Mean load on each of the two journal bearings of the driving gear G, of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="G.bearing.angle" valueReference="61" description="Direction of the mean load on the bearings of the driving gear G, from +x towards +y (fixed frame: x along the line of centres from G to N, y towards the outlet), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="G.bearing.eccentricity" valueReference="62" description="Eccentricity ratio of the bearings of the driving gear G under the mean load (steady Reynolds table); eccentricity 1 and film 0 when no film carries it (bearing.carried = false), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="G.bearing.attitude" valueReference="63" description="Attitude angle of the bearings of the driving gear G under the mean load (steady Reynolds table); eccentricity 1 and film 0 when no film carries it (bearing.carried = false), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="G.bearing.h_min" valueReference="64" description="Minimum film thickness of the bearings of the driving gear G under the mean load (steady Reynolds table); eccentricity 1 and film 0 when no film carries it (bearing.carried = false), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <ScalarVariable name="G.F_z_mean" valueReference="65" description="Mean axial force on the driving gear G (Eq. 69), + towards the rear plate, of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="N.bearing.F" valueReference="70" description="Mean load on each of the two journal bearings of the driven gear N, of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="N.bearing.angle" valueReference="71" description="Direction of the mean load on the bearings of the driven gear N, from +x towards +y (fixed frame: x along the line of centres from G to N, y towards the outlet), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="N.bearing.eccentricity" valueReference="72" description="Eccentricity ratio of the bearings of the driven gear N under the mean load (steady Reynolds table); eccentricity 1 and film 0 when no film carries it (bearing.carried = false), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="N.bearing.attitude" valueReference="73" description="Attitude angle of the bearings of the driven gear N under the mean load (steady Reynolds table); eccentricity 1 and film 0 when no film carries it (bearing.carried = false), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="N.bearing.h_min" valueReference="74" description="Minimum film thickness of the bearings of the driven gear N under the mean load (steady Reynolds table); eccentricity 1 and film 0 when no film carries it (bearing.carried = false), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m" displayUnit="um"/>
    </ScalarVariable>
    <ScalarVariable name="N.F_z_mean" valueReference="75" description="Mean axial force on the driven gear N (Eq. 69), + towards the rear plate, of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="revolutions" valueReference="30" description="Completed revolutions since the start (saturates at 2^31 - 1)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="micromotion.iterations" valueReference="31" description="Centre updates made by the micromotion loop at initialisation (0 with micromotion = false)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="solver.steps" valueReference="32" description="Accepted BDF steps of this instance since initialisation was left (the micromotion loop of the initialisation not included; not rolled back by fmi2SetFMUstate)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="solver.rhs_evaluations" valueReference="33" description="Right-hand-side evaluations of this instance since initialisation was left (the micromotion loop of the initialisation not included; not rolled back by fmi2SetFMUstate)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="solver.jacobian_evaluations" valueReference="34" description="Jacobian evaluations of this instance since initialisation was left (the micromotion loop of the initialisation not included; not rolled back by fmi2SetFMUstate)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="solver.error_test_failures" valueReference="35" description="Steps rejected by the error test of this instance since initialisation was left (the micromotion loop of the initialisation not included; not rolled back by fmi2SetFMUstate)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="micromotion.converged" valueReference="30" description="The micromotion loop at initialisation ended with a centre move below 0.1 um (false with micromotion = false)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="G.bearing.carried" valueReference="31" description="A film carries the mean load of the last completed revolution on the bearings of G (eccentricity ratio &lt;= 0.995); false before the first revolution" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="N.bearing.carried" valueReference="32" description="A film carries the mean load of the last completed revolution on the bearings of N (eccentricity ratio &lt;= 0.995); false before the first revolution" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="flows.windowed" valueReference="33" description="outlet.Q and inlet.Q are means over the last one to two table steps of rotation (true), or the instantaneous orifice flows at the present pressures (false): at t = 0, where they reflect the start pressures (a delivery flow of about -78 L/min at the default inputs), and with the shaft at rest. Skip samples with false when plotting the flow ripple" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="fluid.rho" valueReference="100" description="Liquid density at atmospheric pressure and 40 deg C (thesis Table 4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" start="851.0"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.mu" valueReference="101" description="Dynamic viscosity at atmospheric pressure and 40 deg C (Table 4: 44.2 mm2/s with its density); left out with `grade` or the kinematic viscosities" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa.s" start="0.03763"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.beta0" valueReference="102" description="Liquid bulk modulus at zero gauge pressure and 40 deg C, beta_0" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="bar" start="1100000000.0"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.K_beta" valueReference="103" description="Bulk-modulus pressure coefficient K_l (beta = beta_0 + K_l p)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="9.0"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.air_fraction" valueReference="104" description="Volume fraction of undissolved air at atmospheric pressure" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.p_vapour" valueReference="105" description="Vapour (saturation) pressure, absolute (Table 4): the gas bubbles hold saturated vapour, and the mixture pressure stays above it" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="bar" start="0.09999999999999999"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.alpha_mu" valueReference="106" description="Viscosity-pressure coefficient alpha of the Barus law mu = mu_0 exp(alpha p) (Table 4 gives a constant viscosity)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/Pa" displayUnit="1/bar" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.gas_fraction" valueReference="107" description="Mass of gas dissolved per mass of oil at saturation (Table 4), released in equilibrium (Henry&apos;s law) below the gas saturation pressure" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="2.94e-5"/>
    </ScalarVariable>
    <ScalarVariable name="fluid.p_gas_sat" valueReference="108" description="Gas saturation pressure, absolute: the pressure at which that gas content is the equilibrium one (Table 4&apos;s dissolved-gas reference pressure)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" displayUnit="bar" start="25000.0"/>
    </ScalarVariable>
    <ScalarVariable name="gap.tip" valueReference="110" description="Radial gap between the tooth tips and the housing bore, gears centred" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="um" start="1.9999999999999998e-5"/>
    </ScalarVariable>
    <ScalarVariable name="gap.lateral" valueReference="111" description="Axial gap between the gear side faces and each wear plate" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="um" start="9.999999999999999e-6"/>
    </ScalarVariable>
    <ScalarVariable name="orifice.Cd_max" valueReference="120" description="Maximum discharge coefficient of the orifice law, C_d,max (Eq. 3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.7"/>
    </ScalarVariable>
    <ScalarVariable name="orifice.lambda_crit" valueReference="121" description="Critical flow number of the orifice law, lambda_crit (Eq. 3; 1000 is Amesim&apos;s default)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="1000.0"/>
    </ScalarVariable>
    <ScalarVariable name="solver.rtol" valueReference="130" description="Relative tolerance of the chamber pressures (BDF error control)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="1e-6"/>
    </ScalarVariable>
    <ScalarVariable name="solver.table_step" valueReference="131" description="Shaft-angle spacing of the surface tables" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" start="0.004363323129985824"/>
    </ScalarVariable>
    <ScalarVariable name="gears.flank_roughness" valueReference="140" description="RMS surface roughness of the tooth flanks: the roughness factor C_R = 50 / (50 - S) of Benedict &amp; Kelley&apos;s contact friction (S in micro-inch; 1.27 um is its pole) scales the friction coefficient. 0 = smooth flanks (C_R = 1); a ground finish of 0.4 um raises the friction by 1.46" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" displayUnit="um" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="inputs.linear" valueReference="1" description="false: inputs are held over a communication step; true: they move linearly from their previous values to the new ones over the step (one-step lag)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="micromotion" valueReference="2" description="false: gear centres fixed at the bore centres; true: fmi2ExitInitializationMode converges the micromotion loop (thesis Figure 8) at the initial inputs, then the centres follow the journal centres under each revolution&apos;s mean loads with a first-order lag of one revolution" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="outlet.tlm" valueReference="3" description="false: the outlet port is at the pressure input outlet.p; true: transmission-line coupling, the outlet port is a control volume (initial pressure outlet.p) discharging Q = (p_port - outlet.c) / outlet.Zc into the line" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="pumpFile" valueReference="1" description="Pump definition file (TOML, path or file:// URI); empty = resources/pump.toml. Must have 12 teeth like the packaged pump" causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
    <ScalarVariable name="fidelity" valueReference="2" description="Structural, set before initialisation: full = the tooth-resolved model; source = the Norton source of the source table (mean flows, torque and their ripple interpolated in speed and pressure, behind the source impedance; docs/source.md); mean = the same without ripple. A point outside the table is refused" causality="parameter" variability="fixed" initial="exact">
      <String start="full"/>
    </ScalarVariable>
    <ScalarVariable name="sourceFile" valueReference="3" description="Source table of fidelity = source / mean (source.json of gearpump source; path or file:// URI); empty = resources/source.json" causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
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
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="46" dependencies=""/>
      <Unknown index="47" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
      <Unknown index="52" dependencies=""/>
      <Unknown index="53" dependencies=""/>
      <Unknown index="54" dependencies=""/>
      <Unknown index="55" dependencies=""/>
      <Unknown index="56" dependencies=""/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="65" dependencies=""/>
      <Unknown index="66" dependencies=""/>
      <Unknown index="67" dependencies=""/>
      <Unknown index="68" dependencies=""/>
      <Unknown index="69" dependencies=""/>
      <Unknown index="70" dependencies=""/>
      <Unknown index="71" dependencies=""/>
      <Unknown index="72" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="74" dependencies=""/>
      <Unknown index="75" dependencies=""/>
      <Unknown index="76" dependencies=""/>
      <Unknown index="77" dependencies=""/>
      <Unknown index="78" dependencies=""/>
      <Unknown index="79" dependencies=""/>
      <Unknown index="80" dependencies=""/>
      <Unknown index="81" dependencies=""/>
      <Unknown index="82" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies=""/>
      <Unknown index="85" dependencies=""/>
      <Unknown index="86" dependencies=""/>
      <Unknown index="87" dependencies=""/>
      <Unknown index="88" dependencies=""/>
      <Unknown index="89" dependencies=""/>
      <Unknown index="90" dependencies=""/>
      <Unknown index="91" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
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
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55"/>
      <Unknown index="56"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="74"/>
      <Unknown index="75"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
