<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="GearPump" instantiationToken="{3a054c27-8c32-55fb-aaf2-e3d65bb672eb}" description="External gear pump, lumped parameters per tooth-space volume: gearpump reference pump (helical, 14.5 cm3/rev nominal) (z = 12; nominal displacement 14.50 cm3/rev by the single-flank formula; in dual-flank contact the chambers carry more, the output `displacement`, against which eta_v is taken)" version="0.1.0" generationTool="gearpump 0.1.0" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="GearPump" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="K">
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="s" unit="s"/>
    <Float64Type name="Pa (bar)" unit="Pa" displayUnit="bar"/>
    <Float64Type name="rad/s (rev/min)" unit="rad/s" displayUnit="rev/min"/>
    <Float64Type name="Pa.s/m3" unit="Pa.s/m3"/>
    <Float64Type name="K" unit="K"/>
    <Float64Type name="m3/s (l/min)" unit="m3/s" displayUnit="l/min"/>
    <Float64Type name="m3 (cm3)" unit="m3" displayUnit="cm3"/>
    <Float64Type name="N.m" unit="N.m"/>
    <Float64Type name="rad (deg)" unit="rad" displayUnit="deg"/>
    <Float64Type name="1" unit="1"/>
    <Float64Type name="N" unit="N"/>
    <Float64Type name="m (um)" unit="m" displayUnit="um"/>
    <Float64Type name="kg/m3" unit="kg/m3"/>
    <Float64Type name="Pa.s" unit="Pa.s"/>
    <Float64Type name="1/Pa (1/bar)" unit="1/Pa" displayUnit="1/bar"/>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Instantiation, parameters applied, tables built, revolutions"/>
    <Category name="logStatusWarning" description="Calls that returned fmi3Warning"/>
    <Category name="logStatusDiscard" description="Calls that returned fmi3Discard (a step the solver could not complete)"/>
    <Category name="logStatusError" description="Calls that returned fmi3Error (refused calls, invalid values)"/>
    <Category name="logStatusFatal" description="Calls that returned fmi3Fatal (internal errors)"/>
    <Category name="logAll" description="Every message"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="0.2" tolerance="1e-6" stepSize="0.0001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" declaredType="s"/>
    <Float64 name="inlet.p" valueReference="1" description="Inlet port pressure, absolute" causality="input" variability="continuous" declaredType="Pa (bar)" start="112000.0"/>
    <Float64 name="outlet.p" valueReference="2" description="Outlet port pressure, absolute" causality="input" variability="continuous" declaredType="Pa (bar)" start="20000000.0"/>
    <Float64 name="shaft.w" valueReference="3" description="Driving-shaft speed, &gt;= 0 (reverse rotation is not modelled)" causality="input" variability="continuous" declaredType="rad/s (rev/min)" start="157.08"/>
    <Float64 name="outlet.c" valueReference="4" description="TLM wave variable of the line at the outlet (used when outlet.tlm): p_port = c + Zc Q" causality="input" variability="continuous" declaredType="Pa (bar)" start="20000000.0"/>
    <Float64 name="outlet.Zc" valueReference="5" description="TLM characteristic impedance of the line at the outlet (used when outlet.tlm), &gt; 0" causality="input" variability="continuous" declaredType="Pa.s/m3" start="12000000000.0"/>
    <Float64 name="fluid.T" valueReference="6" description="Fluid temperature, reached at the end of each step on a straight line from the previous value (a one-step lag): viscosity, density and bulk modulus follow (no heat balance of the pump is modelled)" causality="input" variability="continuous" declaredType="K" start="313.15"/>
    <Float64 name="outlet.Q" valueReference="10" description="Delivery flow into the outlet port at the communication point: volume delivered since the latest table sample at least one table step (solver.table_step of rotation) back, over that time (robust to the solver tolerance; the orifice flow itself with the shaft stopped)" causality="output" variability="continuous" initial="calculated" declaredType="m3/s (l/min)"/>
    <Float64 name="inlet.Q" valueReference="11" description="Suction flow from the inlet port at the communication point: volume sucked since the latest table sample at least one table step back, over that time" causality="output" variability="continuous" initial="calculated" declaredType="m3/s (l/min)"/>
    <Float64 name="outlet.Q_avg" valueReference="12" description="Delivery flow averaged over the last communication step" causality="output" variability="continuous" initial="calculated" declaredType="m3/s (l/min)"/>
    <Float64 name="inlet.Q_avg" valueReference="13" description="Suction flow averaged over the last communication step" causality="output" variability="continuous" initial="calculated" declaredType="m3/s (l/min)"/>
    <Float64 name="outlet.V" valueReference="14" description="Volume delivered since the start" causality="output" variability="continuous" initial="calculated" declaredType="m3 (cm3)"/>
    <Float64 name="shaft.tau" valueReference="15" description="Shaft torque (pressure, gap, bearing and teeth-contact friction, Eq. 12-13)" causality="output" variability="continuous" initial="calculated" declaredType="N.m"/>
    <Float64 name="shaft.phi" valueReference="16" description="Driving-shaft angle, accumulated since the start" causality="output" variability="continuous" initial="calculated" declaredType="rad (deg)"/>
    <Float64 name="Q_mean" valueReference="20" description="Mean delivery flow of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="m3/s (l/min)"/>
    <Float64 name="eta_v" valueReference="21" description="Volumetric efficiency of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="1"/>
    <Float64 name="flow_nonuniformity" valueReference="22" description="(max - min) / mean delivery flow over the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="1"/>
    <Float64 name="p_chamber_max" valueReference="23" description="Highest chamber pressure over the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="Pa (bar)"/>
    <Float64 name="pG" valueReference="1000" description="Pressure of tooth-space volume k of the driving gear (element k of the array, k = 1..12)" causality="output" variability="continuous" initial="calculated" declaredType="Pa (bar)">
      <Dimension start="12"/>
    </Float64>
    <Float64 name="pN" valueReference="2000" description="Pressure of tooth-space volume k of the driven gear (element k of the array, k = 1..12)" causality="output" variability="continuous" initial="calculated" declaredType="Pa (bar)">
      <Dimension start="12"/>
    </Float64>
    <Float64 name="G.F_x" valueReference="30" description="Net radial force on the driving gear G, x component (fixed frame: x along the line of centres from G to N, y towards the outlet), at the communication point: pressure, friction and contact (Eq. 67-68); the load its two journal bearings carry together" causality="output" variability="continuous" initial="calculated" declaredType="N"/>
    <Float64 name="G.F_y" valueReference="31" description="Net radial force on the driving gear G, y component (fixed frame: x along the line of centres from G to N, y towards the outlet), at the communication point: pressure, friction and contact (Eq. 67-68); the load its two journal bearings carry together" causality="output" variability="continuous" initial="calculated" declaredType="N"/>
    <Float64 name="G.F_z" valueReference="34" description="Net axial force on the driving gear G at the communication point (Eq. 69), + towards the rear plate; 0 for spur gears" causality="output" variability="continuous" initial="calculated" declaredType="N"/>
    <Float64 name="N.F_x" valueReference="32" description="Net radial force on the driven gear N, x component (fixed frame: x along the line of centres from G to N, y towards the outlet), at the communication point: pressure, friction and contact (Eq. 67-68); the load its two journal bearings carry together" causality="output" variability="continuous" initial="calculated" declaredType="N"/>
    <Float64 name="N.F_y" valueReference="33" description="Net radial force on the driven gear N, y component (fixed frame: x along the line of centres from G to N, y towards the outlet), at the communication point: pressure, friction and contact (Eq. 67-68); the load its two journal bearings carry together" causality="output" variability="continuous" initial="calculated" declaredType="N"/>
    <Float64 name="N.F_z" valueReference="35" description="Net axial force on the driven gear N at the communication point (Eq. 69), + towards the rear plate; 0 for spur gears" causality="output" variability="continuous" initial="calculated" declaredType="N"/>
    <Float64 name="contact.F" valueReference="36" description="Teeth contact force along the transverse line of action at the communication point (Eq. 63), positive when G drives N" causality="output" variability="continuous" initial="calculated" declaredType="N"/>
    <Float64 name="shaft.tau_pressure" valueReference="37" description="Pressure part of the shaft torque at the communication point (Eq. 12-13; shaft.tau minus the friction of the gaps)" causality="output" variability="continuous" initial="calculated" declaredType="N.m"/>
    <Float64 name="G.centre.x" valueReference="38" description="Offset of the driving gear G&apos;s centre from its bore centre, x component (fixed frame: x along the line of centres from G to N, y towards the outlet); 0 with fixed centres (micromotion = false)" causality="output" variability="continuous" initial="calculated" declaredType="m (um)"/>
    <Float64 name="G.centre.y" valueReference="39" description="Offset of the driving gear G&apos;s centre from its bore centre, y component (fixed frame: x along the line of centres from G to N, y towards the outlet); 0 with fixed centres (micromotion = false)" causality="output" variability="continuous" initial="calculated" declaredType="m (um)"/>
    <Float64 name="N.centre.x" valueReference="40" description="Offset of the driven gear N&apos;s centre from its bore centre, x component (fixed frame: x along the line of centres from G to N, y towards the outlet); 0 with fixed centres (micromotion = false)" causality="output" variability="continuous" initial="calculated" declaredType="m (um)"/>
    <Float64 name="N.centre.y" valueReference="41" description="Offset of the driven gear N&apos;s centre from its bore centre, y component (fixed frame: x along the line of centres from G to N, y towards the outlet); 0 with fixed centres (micromotion = false)" causality="output" variability="continuous" initial="calculated" declaredType="m (um)"/>
    <Float64 name="tau_mean" valueReference="50" description="Mean shaft torque (Eq. 12-13: pressure, gap, bearing and teeth-contact friction; neglected: churning, gear inertia), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="N.m"/>
    <Float64 name="tau_pressure_mean" valueReference="51" description="Mean pressure part of the shaft torque, of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="N.m"/>
    <Float64 name="tau_friction_mean" valueReference="52" description="Mean gap-friction part of the shaft torque (tip, side and radial gaps, Eq. 29-41), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="N.m"/>
    <Float64 name="tau_bearing_mean" valueReference="80" description="Mean journal-bearing friction part of the shaft torque (M_bear of Eq. 12, four bearings, Reynolds film), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="N.m"/>
    <Float64 name="tau_mesh_mean" valueReference="81" description="Mean teeth-contact friction part of the shaft torque (M_EHL of Eq. 12, Benedict-Kelley friction coefficient), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="N.m"/>
    <Float64 name="eta_hm" valueReference="53" description="Hydromechanical efficiency (p_out - p_in) D / (2 pi tau_mean), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="1"/>
    <Float64 name="eta_total" valueReference="54" description="Total efficiency (p_out - p_in) Q_mean / (tau_mean omega), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="1"/>
    <Float64 name="contact.F_mean" valueReference="55" description="Mean teeth contact force along the line of action (Eq. 63), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="N"/>
    <Float64 name="Q_suction_mean" valueReference="56" description="Mean suction flow, of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="m3/s (l/min)"/>
    <Float64 name="p_chamber_min" valueReference="57" description="Lowest chamber pressure, of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="Pa (bar)"/>
    <Float64 name="mass_balance_error" valueReference="58" description="Mass balance (m_in - m_out - m_drain - change of stored mass) / m_out, of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="1"/>
    <Float64 name="gas_fraction_max" valueReference="24" description="Largest volume fraction of released gas (dissolved gas out of solution below its saturation pressure, with the vapour in its bubbles) of any chamber, of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="1"/>
    <Float64 name="dp_suction_mean" valueReference="90" description="Mean pressure loss of the suction between the inlet port and the chambers: the power dissipated in the openings that join them (port and inlet-side grooves, Eq. 2-5) over the flow through them, of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="Pa (bar)"/>
    <Float64 name="gas_release_span" valueReference="25" description="Longest shaft-angle span over which one chamber holds released gas, of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="rad (deg)"/>
    <Float64 name="displacement" valueReference="59" description="Displacement per revolution carried by the chambers (surface tables; theoretical flow = displacement * shaft.w / (2 pi), the reference of eta_v)" causality="output" variability="discrete" initial="calculated" declaredType="m3 (cm3)"/>
    <Float64 name="displacement_nominal" valueReference="89" description="Nominal displacement of the single-flank formula 2 pi b (r_a^2 - r_w^2 - p_bt^2/12), the catalogue figure; smaller than `displacement` in dual-flank contact, whose chambers also carry the pocket behind the second contact" causality="output" variability="discrete" initial="calculated" declaredType="m3 (cm3)"/>
    <Float64 name="G.bearing.F" valueReference="60" description="Mean load on each of the two journal bearings of the driving gear G, of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="N"/>
    <Float64 name="G.bearing.angle" valueReference="61" description="Direction of the mean load on the bearings of the driving gear G, from +x towards +y (fixed frame: x along the line of centres from G to N, y towards the outlet), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="rad (deg)"/>
    <Float64 name="G.bearing.eccentricity" valueReference="62" description="Eccentricity ratio of the bearings of the driving gear G under the mean load (steady Reynolds table); eccentricity 1 and film 0 when no film carries it (bearing.carried = false), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="1"/>
    <Float64 name="G.bearing.attitude" valueReference="63" description="Attitude angle of the bearings of the driving gear G under the mean load (steady Reynolds table); eccentricity 1 and film 0 when no film carries it (bearing.carried = false), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="rad (deg)"/>
    <Float64 name="G.bearing.h_min" valueReference="64" description="Minimum film thickness of the bearings of the driving gear G under the mean load (steady Reynolds table); eccentricity 1 and film 0 when no film carries it (bearing.carried = false), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="m (um)"/>
    <Float64 name="G.F_z_mean" valueReference="65" description="Mean axial force on the driving gear G (Eq. 69), + towards the rear plate, of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="N"/>
    <Float64 name="N.bearing.F" valueReference="70" description="Mean load on each of the two journal bearings of the driven gear N, of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="N"/>
    <Float64 name="N.bearing.angle" valueReference="71" description="Direction of the mean load on the bearings of the driven gear N, from +x towards +y (fixed frame: x along the line of centres from G to N, y towards the outlet), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="rad (deg)"/>
    <Float64 name="N.bearing.eccentricity" valueReference="72" description="Eccentricity ratio of the bearings of the driven gear N under the mean load (steady Reynolds table); eccentricity 1 and film 0 when no film carries it (bearing.carried = false), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="1"/>
    <Float64 name="N.bearing.attitude" valueReference="73" description="Attitude angle of the bearings of the driven gear N under the mean load (steady Reynolds table); eccentricity 1 and film 0 when no film carries it (bearing.carried = false), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="rad (deg)"/>
    <Float64 name="N.bearing.h_min" valueReference="74" description="Minimum film thickness of the bearings of the driven gear N under the mean load (steady Reynolds table); eccentricity 1 and film 0 when no film carries it (bearing.carried = false), of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="m (um)"/>
    <Float64 name="N.F_z_mean" valueReference="75" description="Mean axial force on the driven gear N (Eq. 69), + towards the rear plate, of the last completed revolution (0 before the first)" causality="output" variability="discrete" initial="calculated" declaredType="N"/>
    <UInt64 name="revolutions" valueReference="100030" description="Completed revolutions since the start (saturates at 2^31 - 1)" causality="output" variability="discrete" initial="calculated"/>
    <UInt64 name="micromotion.iterations" valueReference="100031" description="Centre updates made by the micromotion loop at initialisation (0 with micromotion = false)" causality="output" variability="discrete" initial="calculated"/>
    <UInt64 name="solver.steps" valueReference="100032" description="Accepted BDF steps of this instance since initialisation was left (the micromotion loop of the initialisation not included; not rolled back by fmi2SetFMUstate)" causality="output" variability="discrete" initial="calculated"/>
    <UInt64 name="solver.rhs_evaluations" valueReference="100033" description="Right-hand-side evaluations of this instance since initialisation was left (the micromotion loop of the initialisation not included; not rolled back by fmi2SetFMUstate)" causality="output" variability="discrete" initial="calculated"/>
    <UInt64 name="solver.jacobian_evaluations" valueReference="100034" description="Jacobian evaluations of this instance since initialisation was left (the micromotion loop of the initialisation not included; not rolled back by fmi2SetFMUstate)" causality="output" variability="discrete" initial="calculated"/>
    <UInt64 name="solver.error_test_failures" valueReference="100035" description="Steps rejected by the error test of this instance since initialisation was left (the micromotion loop of the initialisation not included; not rolled back by fmi2SetFMUstate)" causality="output" variability="discrete" initial="calculated"/>
    <Boolean name="micromotion.converged" valueReference="200030" description="The micromotion loop at initialisation ended with a centre move below 0.1 um (false with micromotion = false)" causality="output" variability="discrete" initial="calculated"/>
    <Boolean name="G.bearing.carried" valueReference="200031" description="A film carries the mean load of the last completed revolution on the bearings of G (eccentricity ratio &lt;= 0.995); false before the first revolution" causality="output" variability="discrete" initial="calculated"/>
    <Boolean name="N.bearing.carried" valueReference="200032" description="A film carries the mean load of the last completed revolution on the bearings of N (eccentricity ratio &lt;= 0.995); false before the first revolution" causality="output" variability="discrete" initial="calculated"/>
    <Boolean name="flows.windowed" valueReference="200033" description="outlet.Q and inlet.Q are means over the last one to two table steps of rotation (true), or the instantaneous orifice flows at the present pressures (false): at t = 0, where they reflect the start pressures (a delivery flow of about -78 L/min at the default inputs), and with the shaft at rest. Skip samples with false when plotting the flow ripple" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="fluid.rho" valueReference="100" description="Liquid density at atmospheric pressure and 40 deg C (thesis Table 4)" causality="parameter" variability="fixed" initial="exact" declaredType="kg/m3" start="851.0"/>
    <Float64 name="fluid.mu" valueReference="101" description="Dynamic viscosity at atmospheric pressure and 40 deg C (Table 4: 44.2 mm2/s with its density); left out with `grade` or the kinematic viscosities" causality="parameter" variability="fixed" initial="exact" declaredType="Pa.s" start="0.03763"/>
    <Float64 name="fluid.beta0" valueReference="102" description="Liquid bulk modulus at zero gauge pressure and 40 deg C, beta_0" causality="parameter" variability="fixed" initial="exact" declaredType="Pa (bar)" start="1100000000.0"/>
    <Float64 name="fluid.K_beta" valueReference="103" description="Bulk-modulus pressure coefficient K_l (beta = beta_0 + K_l p)" causality="parameter" variability="fixed" initial="exact" declaredType="1" start="9.0"/>
    <Float64 name="fluid.air_fraction" valueReference="104" description="Volume fraction of undissolved air at atmospheric pressure" causality="parameter" variability="fixed" initial="exact" declaredType="1" start="0.001"/>
    <Float64 name="fluid.p_vapour" valueReference="105" description="Vapour (saturation) pressure, absolute (Table 4): the gas bubbles hold saturated vapour, and the mixture pressure stays above it" causality="parameter" variability="fixed" initial="exact" declaredType="Pa (bar)" start="0.09999999999999999"/>
    <Float64 name="fluid.alpha_mu" valueReference="106" description="Viscosity-pressure coefficient alpha of the Barus law mu = mu_0 exp(alpha p) (Table 4 gives a constant viscosity)" causality="parameter" variability="fixed" initial="exact" declaredType="1/Pa (1/bar)" start="0.0"/>
    <Float64 name="fluid.gas_fraction" valueReference="107" description="Mass of gas dissolved per mass of oil at saturation (Table 4), released in equilibrium (Henry&apos;s law) below the gas saturation pressure" causality="parameter" variability="fixed" initial="exact" declaredType="1" start="2.94e-5"/>
    <Float64 name="fluid.p_gas_sat" valueReference="108" description="Gas saturation pressure, absolute: the pressure at which that gas content is the equilibrium one (Table 4&apos;s dissolved-gas reference pressure)" causality="parameter" variability="fixed" initial="exact" declaredType="Pa (bar)" start="25000.0"/>
    <Float64 name="gap.tip" valueReference="110" description="Radial gap between the tooth tips and the housing bore, gears centred" causality="parameter" variability="fixed" initial="exact" declaredType="m (um)" start="1.9999999999999998e-5"/>
    <Float64 name="gap.lateral" valueReference="111" description="Axial gap between the gear side faces and each wear plate" causality="parameter" variability="fixed" initial="exact" declaredType="m (um)" start="9.999999999999999e-6"/>
    <Float64 name="orifice.Cd_max" valueReference="120" description="Maximum discharge coefficient of the orifice law, C_d,max (Eq. 3)" causality="parameter" variability="fixed" initial="exact" declaredType="1" start="0.7"/>
    <Float64 name="orifice.lambda_crit" valueReference="121" description="Critical flow number of the orifice law, lambda_crit (Eq. 3; 1000 is Amesim&apos;s default)" causality="parameter" variability="fixed" initial="exact" declaredType="1" start="1000.0"/>
    <Float64 name="solver.rtol" valueReference="130" description="Relative tolerance of the chamber pressures (BDF error control)" causality="parameter" variability="fixed" initial="exact" declaredType="1" start="1e-6"/>
    <Float64 name="solver.table_step" valueReference="131" description="Shaft-angle spacing of the surface tables" causality="parameter" variability="fixed" initial="exact" declaredType="rad (deg)" start="0.004363323129985824"/>
    <Float64 name="gears.flank_roughness" valueReference="140" description="RMS surface roughness of the tooth flanks: the roughness factor C_R = 50 / (50 - S) of Benedict &amp; Kelley&apos;s contact friction (S in micro-inch; 1.27 um is its pole) scales the friction coefficient. 0 = smooth flanks (C_R = 1); a ground finish of 0.4 um raises the friction by 1.46" causality="parameter" variability="fixed" initial="exact" declaredType="m (um)" start="0.0"/>
    <Boolean name="inputs.linear" valueReference="200001" description="false: inputs are held over a communication step; true: they move linearly from their previous values to the new ones over the step (one-step lag)" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Boolean name="micromotion" valueReference="200002" description="false: gear centres fixed at the bore centres; true: fmi2ExitInitializationMode converges the micromotion loop (thesis Figure 8) at the initial inputs, then the centres follow the journal centres under each revolution&apos;s mean loads with a first-order lag of one revolution" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Boolean name="outlet.tlm" valueReference="200003" description="false: the outlet port is at the pressure input outlet.p; true: transmission-line coupling, the outlet port is a control volume (initial pressure outlet.p) discharging Q = (p_port - outlet.c) / outlet.Zc into the line" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <String name="pumpFile" valueReference="300001" description="Pump definition file (TOML, path or file:// URI); empty = resources/pump.toml. Must have 12 teeth like the packaged pump" causality="parameter" variability="fixed" initial="exact">
      <Start value=""/>
    </String>
    <String name="fidelity" valueReference="300002" description="Structural, set before initialisation: full = the tooth-resolved model; source = the Norton source of the source table (mean flows, torque and their ripple interpolated in speed and pressure, behind the source impedance; docs/source.md); mean = the same without ripple. A point outside the table is refused" causality="parameter" variability="fixed" initial="exact">
      <Start value="full"/>
    </String>
    <String name="sourceFile" valueReference="300003" description="Source table of fidelity = source / mean (source.json of gearpump source; path or file:// URI); empty = resources/source.json" causality="parameter" variability="fixed" initial="exact">
      <Start value=""/>
    </String>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="10" dependencies=""/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="12" dependencies=""/>
    <Output valueReference="13" dependencies=""/>
    <Output valueReference="14" dependencies=""/>
    <Output valueReference="15" dependencies=""/>
    <Output valueReference="16" dependencies=""/>
    <Output valueReference="20" dependencies=""/>
    <Output valueReference="21" dependencies=""/>
    <Output valueReference="22" dependencies=""/>
    <Output valueReference="23" dependencies=""/>
    <Output valueReference="1000" dependencies=""/>
    <Output valueReference="2000" dependencies=""/>
    <Output valueReference="30" dependencies=""/>
    <Output valueReference="31" dependencies=""/>
    <Output valueReference="34" dependencies=""/>
    <Output valueReference="32" dependencies=""/>
    <Output valueReference="33" dependencies=""/>
    <Output valueReference="35" dependencies=""/>
    <Output valueReference="36" dependencies=""/>
    <Output valueReference="37" dependencies=""/>
    <Output valueReference="38" dependencies=""/>
    <Output valueReference="39" dependencies=""/>
    <Output valueReference="40" dependencies=""/>
    <Output valueReference="41" dependencies=""/>
    <Output valueReference="50" dependencies=""/>
    <Output valueReference="51" dependencies=""/>
    <Output valueReference="52" dependencies=""/>
    <Output valueReference="80" dependencies=""/>
    <Output valueReference="81" dependencies=""/>
    <Output valueReference="53" dependencies=""/>
    <Output valueReference="54" dependencies=""/>
    <Output valueReference="55" dependencies=""/>
    <Output valueReference="56" dependencies=""/>
    <Output valueReference="57" dependencies=""/>
    <Output valueReference="58" dependencies=""/>
    <Output valueReference="24" dependencies=""/>
    <Output valueReference="90" dependencies=""/>
    <Output valueReference="25" dependencies=""/>
    <Output valueReference="59" dependencies=""/>
    <Output valueReference="89" dependencies=""/>
    <Output valueReference="60" dependencies=""/>
    <Output valueReference="61" dependencies=""/>
    <Output valueReference="62" dependencies=""/>
    <Output valueReference="63" dependencies=""/>
    <Output valueReference="64" dependencies=""/>
    <Output valueReference="65" dependencies=""/>
    <Output valueReference="70" dependencies=""/>
    <Output valueReference="71" dependencies=""/>
    <Output valueReference="72" dependencies=""/>
    <Output valueReference="73" dependencies=""/>
    <Output valueReference="74" dependencies=""/>
    <Output valueReference="75" dependencies=""/>
    <Output valueReference="100030" dependencies=""/>
    <Output valueReference="100031" dependencies=""/>
    <Output valueReference="100032" dependencies=""/>
    <Output valueReference="100033" dependencies=""/>
    <Output valueReference="100034" dependencies=""/>
    <Output valueReference="100035" dependencies=""/>
    <Output valueReference="200030" dependencies=""/>
    <Output valueReference="200031" dependencies=""/>
    <Output valueReference="200032" dependencies=""/>
    <Output valueReference="200033" dependencies=""/>
    <InitialUnknown valueReference="10"/>
    <InitialUnknown valueReference="11"/>
    <InitialUnknown valueReference="12"/>
    <InitialUnknown valueReference="13"/>
    <InitialUnknown valueReference="14"/>
    <InitialUnknown valueReference="15"/>
    <InitialUnknown valueReference="16"/>
    <InitialUnknown valueReference="20"/>
    <InitialUnknown valueReference="21"/>
    <InitialUnknown valueReference="22"/>
    <InitialUnknown valueReference="23"/>
    <InitialUnknown valueReference="1000"/>
    <InitialUnknown valueReference="2000"/>
    <InitialUnknown valueReference="30"/>
    <InitialUnknown valueReference="31"/>
    <InitialUnknown valueReference="34"/>
    <InitialUnknown valueReference="32"/>
    <InitialUnknown valueReference="33"/>
    <InitialUnknown valueReference="35"/>
    <InitialUnknown valueReference="36"/>
    <InitialUnknown valueReference="37"/>
    <InitialUnknown valueReference="38"/>
    <InitialUnknown valueReference="39"/>
    <InitialUnknown valueReference="40"/>
    <InitialUnknown valueReference="41"/>
    <InitialUnknown valueReference="50"/>
    <InitialUnknown valueReference="51"/>
    <InitialUnknown valueReference="52"/>
    <InitialUnknown valueReference="80"/>
    <InitialUnknown valueReference="81"/>
    <InitialUnknown valueReference="53"/>
    <InitialUnknown valueReference="54"/>
    <InitialUnknown valueReference="55"/>
    <InitialUnknown valueReference="56"/>
    <InitialUnknown valueReference="57"/>
    <InitialUnknown valueReference="58"/>
    <InitialUnknown valueReference="24"/>
    <InitialUnknown valueReference="90"/>
    <InitialUnknown valueReference="25"/>
    <InitialUnknown valueReference="59"/>
    <InitialUnknown valueReference="89"/>
    <InitialUnknown valueReference="60"/>
    <InitialUnknown valueReference="61"/>
    <InitialUnknown valueReference="62"/>
    <InitialUnknown valueReference="63"/>
    <InitialUnknown valueReference="64"/>
    <InitialUnknown valueReference="65"/>
    <InitialUnknown valueReference="70"/>
    <InitialUnknown valueReference="71"/>
    <InitialUnknown valueReference="72"/>
    <InitialUnknown valueReference="73"/>
    <InitialUnknown valueReference="74"/>
    <InitialUnknown valueReference="75"/>
    <InitialUnknown valueReference="100030"/>
    <InitialUnknown valueReference="100031"/>
    <InitialUnknown valueReference="100032"/>
    <InitialUnknown valueReference="100033"/>
    <InitialUnknown valueReference="100034"/>
    <InitialUnknown valueReference="100035"/>
    <InitialUnknown valueReference="200030"/>
    <InitialUnknown valueReference="200031"/>
    <InitialUnknown valueReference="200032"/>
    <InitialUnknown valueReference="200033"/>
  </ModelStructure>
</fmiModelDescription>
