<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="HeliController" instantiationToken="{f34923ae-b0fe-f48c-688b-48ca0182f6df}" description="Adaptive hierarchical trajectory-tracking controller for a model-scaled helicopter (Zou, Nonlinear Dynamics 2015): position loop (14)-(15), command attitude (21), attitude loop (25)-(29), allocation (38)" author="HeliFMU" version="0.1.0" generationTool="HeliFMU fmi3" variableNamingConvention="structured">
  <ModelExchange modelIdentifier="heli_controller" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" needsCompletedIntegratorStep="false"/>
  <CoSimulation modelIdentifier="heli_controller" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" maxOutputDerivativeOrder="1" providesIntermediateUpdate="true" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m/s3">
      <BaseUnit m="1" s="-3"/>
    </Unit>
    <Unit name="m/s4">
      <BaseUnit m="1" s="-4"/>
    </Unit>
    <Unit name="N.m/s">
      <BaseUnit kg="1" m="2" s="-3"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="1/m">
      <BaseUnit m="-1"/>
    </Unit>
    <Unit name="s/m">
      <BaseUnit m="-1" s="1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.m.s">
      <BaseUnit kg="1" m="2" s="-1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="m" unit="m"/>
    <Float64Type name="m/s" unit="m/s"/>
    <Float64Type name="m/s2" unit="m/s2"/>
    <Float64Type name="m/s3" unit="m/s3"/>
    <Float64Type name="m/s4" unit="m/s4"/>
    <Float64Type name="N.m/s" unit="N.m/s"/>
    <Float64Type name="rad" unit="rad"/>
    <Float64Type name="rad/s" unit="rad/s"/>
    <Float64Type name="s" unit="s"/>
    <Float64Type name="1/s" unit="1/s"/>
    <Float64Type name="1/m" unit="1/m"/>
    <Float64Type name="s/m" unit="s/m"/>
    <Float64Type name="kg" unit="kg"/>
    <Float64Type name="kg.m2" unit="kg.m2"/>
    <Float64Type name="N" unit="N"/>
    <Float64Type name="N.m" unit="N.m"/>
    <Float64Type name="N.m/rad" unit="N.m/rad"/>
    <Float64Type name="N.m.s" unit="N.m.s"/>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Calls that return fmi2Error (always logged)"/>
    <Category name="logStatusWarning" description="Calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Calls that return fmi2Discard"/>
    <Category name="logEvents" description="Mode changes and events"/>
    <Category name="logCalls" description="Every FMI function call"/>
    <Category name="logInputs" description="Inputs the model corrected before using them (status OK)"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="60.0" tolerance="1e-6" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="999999" description="Simulation time" causality="independent" variability="continuous" declaredType="s"/>
    <Float64 name="l_p" valueReference="0" description="position-loop gain l_p of (14)" causality="parameter" variability="fixed" initial="exact" declaredType="s/m" start="0.5"/>
    <Float64 name="k_p" valueReference="1" description="position-loop gain k_p of (14)" causality="parameter" variability="fixed" initial="exact" declaredType="1/m" start="1.0"/>
    <Float64 name="alpha_p" valueReference="2" description="position-loop gain alpha_p of (14)" causality="parameter" variability="fixed" initial="exact" declaredType="m/s2" start="1.0"/>
    <Float64 name="beta_p" valueReference="3" description="position-loop gain beta_p of (14)" causality="parameter" variability="fixed" initial="exact" declaredType="m/s2" start="4.0"/>
    <Float64 name="k_R" valueReference="4" description="attitude gain k_R of (27)" causality="parameter" variability="fixed" initial="exact" declaredType="1/s" start="8.0"/>
    <Float64 name="k_omega" valueReference="5" description="angular-rate gain k_omega of (28)" causality="parameter" variability="fixed" initial="exact" declaredType="N.m.s" start="8.0"/>
    <Float64 name="gamma_f" valueReference="6" description="adaptation gain gamma_f of (15)" causality="parameter" variability="fixed" initial="exact" start="0.02"/>
    <Float64 name="gamma_tau1" valueReference="7" description="adaptation gain gamma_tau1 of (29)" causality="parameter" variability="fixed" initial="exact" start="0.02"/>
    <Float64 name="gamma_tau2" valueReference="8" description="leakage gain gamma_tau2 of (29)" causality="parameter" variability="fixed" initial="exact" start="2.5"/>
    <Float64 name="eps_f" valueReference="9" description="smoothing width epsilon_f of (14)-(15)" causality="parameter" variability="fixed" initial="exact" declaredType="1/s" start="0.02"/>
    <Float64 name="eps_tau" valueReference="10" description="smoothing width epsilon_tau of (28)-(29)" causality="parameter" variability="fixed" initial="exact" declaredType="rad/s" start="0.02"/>
    <Float64 name="kappa_f_x" valueReference="11" description="bound kappa_f of sigma_hat_x in (15)" causality="parameter" variability="fixed" initial="exact" declaredType="m/s2" start="2.0"/>
    <Float64 name="kappa_f_y" valueReference="12" description="bound kappa_f of sigma_hat_y in (15)" causality="parameter" variability="fixed" initial="exact" declaredType="m/s2" start="2.0"/>
    <Float64 name="kappa_f_z" valueReference="13" description="bound kappa_f of sigma_hat_z in (15)" causality="parameter" variability="fixed" initial="exact" declaredType="m/s2" start="2.0"/>
    <Float64 name="filter_omega" valueReference="14" description="command-filter natural frequency" causality="parameter" variability="fixed" initial="exact" declaredType="rad/s" start="40.0"/>
    <Float64 name="filter_zeta" valueReference="15" description="command-filter damping ratio" causality="parameter" variability="fixed" initial="exact" start="0.9"/>
    <Float64 name="m" valueReference="20" description="nominal mass m used by (20)" causality="parameter" variability="fixed" initial="exact" declaredType="kg" start="8.2"/>
    <Float64 name="J_x" valueReference="21" description="nominal roll inertia J_x" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" start="0.18"/>
    <Float64 name="J_y" valueReference="22" description="nominal pitch inertia J_y" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" start="0.34"/>
    <Float64 name="J_z" valueReference="23" description="nominal yaw inertia J_z" causality="parameter" variability="fixed" initial="exact" declaredType="kg.m2" start="0.28"/>
    <Float64 name="g" valueReference="24" description="gravitational acceleration g" causality="parameter" variability="fixed" initial="exact" declaredType="m/s2" start="9.81"/>
    <Float64 name="h_m" valueReference="25" description="nominal main-rotor hub height above the c.g." causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.235"/>
    <Float64 name="l_m" valueReference="26" description="nominal main-rotor hub offset ahead of the c.g." causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.0"/>
    <Float64 name="h_t" valueReference="27" description="nominal tail-rotor height above the c.g." causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.08"/>
    <Float64 name="l_t" valueReference="28" description="nominal tail-rotor arm behind the c.g." causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.91"/>
    <Float64 name="L_b" valueReference="29" description="nominal hub stiffness, roll" causality="parameter" variability="fixed" initial="exact" declaredType="N.m/rad" start="54.0"/>
    <Float64 name="M_a" valueReference="30" description="nominal hub stiffness, pitch" causality="parameter" variability="fixed" initial="exact" declaredType="N.m/rad" start="54.0"/>
    <Float64 name="C_m" valueReference="31" description="nominal main-rotor torque coefficient of (7) [N^-0.5 m]" causality="parameter" variability="fixed" initial="exact" start="0.002785"/>
    <Float64 name="D_m" valueReference="32" description="nominal main-rotor profile torque of (7)" causality="parameter" variability="fixed" initial="exact" declaredType="N.m" start="4.289"/>
    <Float64 name="C_t" valueReference="33" description="nominal tail-rotor torque coefficient of (7) [N^-0.5 m]" causality="parameter" variability="fixed" initial="exact" start="0.003563"/>
    <Float64 name="D_t" valueReference="34" description="nominal tail-rotor profile torque of (7)" causality="parameter" variability="fixed" initial="exact" declaredType="N.m" start="0.03687"/>
    <Float64 name="p_hover_x" valueReference="40" description="hover point x for reference = 2" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.0"/>
    <Float64 name="p_hover_y" valueReference="41" description="hover point y for reference = 2" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="0.0"/>
    <Float64 name="p_hover_z" valueReference="42" description="hover point z for reference = 2" causality="parameter" variability="fixed" initial="exact" declaredType="m" start="10.0"/>
    <Float64 name="solver_step" valueReference="43" description="largest RK4 substep of the internal states" causality="parameter" variability="fixed" initial="exact" declaredType="s" start="0.001"/>
    <Int32 name="reference" valueReference="50" description="reference trajectory: 0 = external inputs p_ref/v_ref/a_ref, 1 = the paper&apos;s lift and figure-eight, 2 = hover at p_hover" causality="parameter" variability="fixed" initial="exact" min="0" max="2" start="1"/>
    <Float64 name="p_x" valueReference="100" description="measured position x, earth frame" causality="input" variability="continuous" intermediateUpdate="true" declaredType="m" start="0.0"/>
    <Float64 name="p_y" valueReference="101" description="measured position y, earth frame" causality="input" variability="continuous" intermediateUpdate="true" declaredType="m" start="0.0"/>
    <Float64 name="p_z" valueReference="102" description="measured position z (up), earth frame" causality="input" variability="continuous" intermediateUpdate="true" declaredType="m" start="0.0"/>
    <Float64 name="v_x" valueReference="103" description="measured velocity x, earth frame" causality="input" variability="continuous" intermediateUpdate="true" declaredType="m/s" start="0.0"/>
    <Float64 name="v_y" valueReference="104" description="measured velocity y, earth frame" causality="input" variability="continuous" intermediateUpdate="true" declaredType="m/s" start="0.0"/>
    <Float64 name="v_z" valueReference="105" description="measured velocity z, earth frame" causality="input" variability="continuous" intermediateUpdate="true" declaredType="m/s" start="0.0"/>
    <Float64 name="R_11" valueReference="106" description="measured rotation body to earth, row 1 column 1" causality="input" variability="continuous" intermediateUpdate="true" start="1.0"/>
    <Float64 name="R_12" valueReference="107" description="measured rotation body to earth, row 1 column 2" causality="input" variability="continuous" intermediateUpdate="true" start="0.0"/>
    <Float64 name="R_13" valueReference="108" description="measured rotation body to earth, row 1 column 3" causality="input" variability="continuous" intermediateUpdate="true" start="0.0"/>
    <Float64 name="R_21" valueReference="109" description="measured rotation body to earth, row 2 column 1" causality="input" variability="continuous" intermediateUpdate="true" start="0.0"/>
    <Float64 name="R_22" valueReference="110" description="measured rotation body to earth, row 2 column 2" causality="input" variability="continuous" intermediateUpdate="true" start="1.0"/>
    <Float64 name="R_23" valueReference="111" description="measured rotation body to earth, row 2 column 3" causality="input" variability="continuous" intermediateUpdate="true" start="0.0"/>
    <Float64 name="R_31" valueReference="112" description="measured rotation body to earth, row 3 column 1" causality="input" variability="continuous" intermediateUpdate="true" start="0.0"/>
    <Float64 name="R_32" valueReference="113" description="measured rotation body to earth, row 3 column 2" causality="input" variability="continuous" intermediateUpdate="true" start="0.0"/>
    <Float64 name="R_33" valueReference="114" description="measured rotation body to earth, row 3 column 3" causality="input" variability="continuous" intermediateUpdate="true" start="1.0"/>
    <Float64 name="omega_x" valueReference="115" description="measured body angular velocity x" causality="input" variability="continuous" intermediateUpdate="true" declaredType="rad/s" start="0.0"/>
    <Float64 name="omega_y" valueReference="116" description="measured body angular velocity y" causality="input" variability="continuous" intermediateUpdate="true" declaredType="rad/s" start="0.0"/>
    <Float64 name="omega_z" valueReference="117" description="measured body angular velocity z" causality="input" variability="continuous" intermediateUpdate="true" declaredType="rad/s" start="0.0"/>
    <Float64 name="p_ref_x" valueReference="118" description="external reference position x (reference = 0)" causality="input" variability="continuous" intermediateUpdate="true" declaredType="m" start="0.0"/>
    <Float64 name="p_ref_y" valueReference="119" description="external reference position y (reference = 0)" causality="input" variability="continuous" intermediateUpdate="true" declaredType="m" start="0.0"/>
    <Float64 name="p_ref_z" valueReference="120" description="external reference position z (reference = 0)" causality="input" variability="continuous" intermediateUpdate="true" declaredType="m" start="0.0"/>
    <Float64 name="v_ref_x" valueReference="121" description="external reference velocity x (reference = 0)" causality="input" variability="continuous" intermediateUpdate="true" declaredType="m/s" start="0.0"/>
    <Float64 name="v_ref_y" valueReference="122" description="external reference velocity y (reference = 0)" causality="input" variability="continuous" intermediateUpdate="true" declaredType="m/s" start="0.0"/>
    <Float64 name="v_ref_z" valueReference="123" description="external reference velocity z (reference = 0)" causality="input" variability="continuous" intermediateUpdate="true" declaredType="m/s" start="0.0"/>
    <Float64 name="a_ref_x" valueReference="124" description="external reference acceleration x (reference = 0)" causality="input" variability="continuous" intermediateUpdate="true" declaredType="m/s2" start="0.0"/>
    <Float64 name="a_ref_y" valueReference="125" description="external reference acceleration y (reference = 0)" causality="input" variability="continuous" intermediateUpdate="true" declaredType="m/s2" start="0.0"/>
    <Float64 name="a_ref_z" valueReference="126" description="external reference acceleration z (reference = 0)" causality="input" variability="continuous" intermediateUpdate="true" declaredType="m/s2" start="0.0"/>
    <Float64 name="T_m" valueReference="200" description="main-rotor thrust command T_m = m ||U|| (20)" causality="output" variability="continuous" initial="calculated" declaredType="N"/>
    <Float64 name="T_t" valueReference="201" description="tail-rotor thrust command from the allocation (38)" causality="output" variability="continuous" initial="calculated" declaredType="N"/>
    <Float64 name="a_s" valueReference="202" description="longitudinal flapping command from the allocation (38)" causality="output" variability="continuous" initial="calculated" declaredType="rad"/>
    <Float64 name="b_s" valueReference="203" description="lateral flapping command from the allocation (38)" causality="output" variability="continuous" initial="calculated" declaredType="rad"/>
    <Float64 name="p_c_x" valueReference="204" description="reference position in use x" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <Float64 name="p_c_y" valueReference="205" description="reference position in use y" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <Float64 name="p_c_z" valueReference="206" description="reference position in use z" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <Float64 name="p_e_x" valueReference="207" description="position error p - p_c x" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <Float64 name="p_e_y" valueReference="208" description="position error p - p_c y" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <Float64 name="p_e_z" valueReference="209" description="position error p - p_c z" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <Float64 name="e_R_x" valueReference="210" description="attitude error e_R of (25), x" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="e_R_y" valueReference="211" description="attitude error e_R of (25), y" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="e_R_z" valueReference="212" description="attitude error e_R of (25), z" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="e_R_norm" valueReference="213" description="||e_R||, below 1 when no singularity" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="sigma_hat_x" valueReference="214" description="adaptive bound estimate sigma_hat of (15), x" causality="output" variability="continuous" initial="calculated" declaredType="m/s2"/>
    <Float64 name="sigma_hat_y" valueReference="215" description="adaptive bound estimate sigma_hat of (15), y" causality="output" variability="continuous" initial="calculated" declaredType="m/s2"/>
    <Float64 name="sigma_hat_z" valueReference="216" description="adaptive bound estimate sigma_hat of (15), z" causality="output" variability="continuous" initial="calculated" declaredType="m/s2"/>
    <Float64 name="zeta_hat_x" valueReference="217" description="adaptive bound estimate varsigma_hat of (29), x" causality="output" variability="continuous" initial="calculated" declaredType="N.m"/>
    <Float64 name="zeta_hat_y" valueReference="218" description="adaptive bound estimate varsigma_hat of (29), y" causality="output" variability="continuous" initial="calculated" declaredType="N.m"/>
    <Float64 name="zeta_hat_z" valueReference="219" description="adaptive bound estimate varsigma_hat of (29), z" causality="output" variability="continuous" initial="calculated" declaredType="N.m"/>
    <Float64 name="U_x" valueReference="220" description="position-loop control U of (14), x" causality="output" variability="continuous" initial="calculated" declaredType="m/s2"/>
    <Float64 name="U_y" valueReference="221" description="position-loop control U of (14), y" causality="output" variability="continuous" initial="calculated" declaredType="m/s2"/>
    <Float64 name="U_z" valueReference="222" description="position-loop control U of (14), z" causality="output" variability="continuous" initial="calculated" declaredType="m/s2"/>
    <Float64 name="filter_x1_x" valueReference="230" description="command filter state x1 (filtered U), x" causality="local" variability="continuous" initial="calculated" declaredType="m/s2"/>
    <Float64 name="filter_x1_y" valueReference="231" description="command filter state x1 (filtered U), y" causality="local" variability="continuous" initial="calculated" declaredType="m/s2"/>
    <Float64 name="filter_x1_z" valueReference="232" description="command filter state x1 (filtered U), z" causality="local" variability="continuous" initial="calculated" declaredType="m/s2"/>
    <Float64 name="filter_x2_x" valueReference="233" description="command filter state x2 (filtered dU/dt), x" causality="local" variability="continuous" initial="calculated" declaredType="m/s3"/>
    <Float64 name="filter_x2_y" valueReference="234" description="command filter state x2 (filtered dU/dt), y" causality="local" variability="continuous" initial="calculated" declaredType="m/s3"/>
    <Float64 name="filter_x2_z" valueReference="235" description="command filter state x2 (filtered dU/dt), z" causality="local" variability="continuous" initial="calculated" declaredType="m/s3"/>
    <Float64 name="der(sigma_hat_x)" valueReference="300" description="derivative of sigma_hat_x" causality="local" variability="continuous" initial="calculated" declaredType="m/s3" derivative="214"/>
    <Float64 name="der(sigma_hat_y)" valueReference="301" description="derivative of sigma_hat_y" causality="local" variability="continuous" initial="calculated" declaredType="m/s3" derivative="215"/>
    <Float64 name="der(sigma_hat_z)" valueReference="302" description="derivative of sigma_hat_z" causality="local" variability="continuous" initial="calculated" declaredType="m/s3" derivative="216"/>
    <Float64 name="der(zeta_hat_x)" valueReference="303" description="derivative of zeta_hat_x" causality="local" variability="continuous" initial="calculated" declaredType="N.m/s" derivative="217"/>
    <Float64 name="der(zeta_hat_y)" valueReference="304" description="derivative of zeta_hat_y" causality="local" variability="continuous" initial="calculated" declaredType="N.m/s" derivative="218"/>
    <Float64 name="der(zeta_hat_z)" valueReference="305" description="derivative of zeta_hat_z" causality="local" variability="continuous" initial="calculated" declaredType="N.m/s" derivative="219"/>
    <Float64 name="der(filter_x1_x)" valueReference="306" description="derivative of filter_x1_x" causality="local" variability="continuous" initial="calculated" declaredType="m/s3" derivative="230"/>
    <Float64 name="der(filter_x1_y)" valueReference="307" description="derivative of filter_x1_y" causality="local" variability="continuous" initial="calculated" declaredType="m/s3" derivative="231"/>
    <Float64 name="der(filter_x1_z)" valueReference="308" description="derivative of filter_x1_z" causality="local" variability="continuous" initial="calculated" declaredType="m/s3" derivative="232"/>
    <Float64 name="der(filter_x2_x)" valueReference="309" description="derivative of filter_x2_x" causality="local" variability="continuous" initial="calculated" declaredType="m/s4" derivative="233"/>
    <Float64 name="der(filter_x2_y)" valueReference="310" description="derivative of filter_x2_y" causality="local" variability="continuous" initial="calculated" declaredType="m/s4" derivative="234"/>
    <Float64 name="der(filter_x2_z)" valueReference="311" description="derivative of filter_x2_z" causality="local" variability="continuous" initial="calculated" declaredType="m/s4" derivative="235"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="200" dependencies="100 101 102 103 104 105 118 119 120 121 122 123 124 125 126 214 215 216"/>
    <Output valueReference="201" dependencies="100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 214 215 216 217 218 219 230 231 232 233 234 235"/>
    <Output valueReference="202" dependencies="100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 214 215 216 217 218 219 230 231 232 233 234 235"/>
    <Output valueReference="203" dependencies="100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123 124 125 126 214 215 216 217 218 219 230 231 232 233 234 235"/>
    <Output valueReference="204" dependencies="118" dependenciesKind="fixed"/>
    <Output valueReference="205" dependencies="119" dependenciesKind="fixed"/>
    <Output valueReference="206" dependencies="120" dependenciesKind="fixed"/>
    <Output valueReference="207" dependencies="100 118" dependenciesKind="constant fixed"/>
    <Output valueReference="208" dependencies="101 119" dependenciesKind="constant fixed"/>
    <Output valueReference="209" dependencies="102 120" dependenciesKind="constant fixed"/>
    <Output valueReference="210" dependencies="106 107 108 109 110 111 112 113 114 230 231 232"/>
    <Output valueReference="211" dependencies="106 107 108 109 110 111 112 113 114 230 231 232"/>
    <Output valueReference="212" dependencies="106 107 108 109 110 111 112 113 114 230 231 232"/>
    <Output valueReference="213" dependencies="106 107 108 109 110 111 112 113 114 230 231 232"/>
    <Output valueReference="214" dependencies="214" dependenciesKind="constant"/>
    <Output valueReference="215" dependencies="215" dependenciesKind="constant"/>
    <Output valueReference="216" dependencies="216" dependenciesKind="constant"/>
    <Output valueReference="217" dependencies="217" dependenciesKind="constant"/>
    <Output valueReference="218" dependencies="218" dependenciesKind="constant"/>
    <Output valueReference="219" dependencies="219" dependenciesKind="constant"/>
    <Output valueReference="220" dependencies="100 103 118 121 124 214" dependenciesKind="dependent dependent dependent dependent fixed dependent"/>
    <Output valueReference="221" dependencies="101 104 119 122 125 215" dependenciesKind="dependent dependent dependent dependent fixed dependent"/>
    <Output valueReference="222" dependencies="102 105 120 123 126 216" dependenciesKind="dependent dependent dependent dependent fixed dependent"/>
    <ContinuousStateDerivative valueReference="300" dependencies="100 103 118 121 214"/>
    <ContinuousStateDerivative valueReference="301" dependencies="101 104 119 122 215"/>
    <ContinuousStateDerivative valueReference="302" dependencies="102 105 120 123 216"/>
    <ContinuousStateDerivative valueReference="303" dependencies="106 107 108 109 110 111 112 113 114 115 217 230 231 232 233 234 235" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent fixed dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="304" dependencies="106 107 108 109 110 111 112 113 114 116 218 230 231 232 233 234 235" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent fixed dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="305" dependencies="106 107 108 109 110 111 112 113 114 117 219 230 231 232 233 234 235" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent fixed dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="306" dependencies="233" dependenciesKind="constant"/>
    <ContinuousStateDerivative valueReference="307" dependencies="234" dependenciesKind="constant"/>
    <ContinuousStateDerivative valueReference="308" dependencies="235" dependenciesKind="constant"/>
    <ContinuousStateDerivative valueReference="309" dependencies="100 103 118 121 124 214 230 233" dependenciesKind="dependent dependent dependent dependent fixed dependent fixed fixed"/>
    <ContinuousStateDerivative valueReference="310" dependencies="101 104 119 122 125 215 231 234" dependenciesKind="dependent dependent dependent dependent fixed dependent fixed fixed"/>
    <ContinuousStateDerivative valueReference="311" dependencies="102 105 120 123 126 216 232 235" dependenciesKind="dependent dependent dependent dependent fixed dependent fixed fixed"/>
    <InitialUnknown valueReference="200"/>
    <InitialUnknown valueReference="201"/>
    <InitialUnknown valueReference="202"/>
    <InitialUnknown valueReference="203"/>
    <InitialUnknown valueReference="204"/>
    <InitialUnknown valueReference="205"/>
    <InitialUnknown valueReference="206"/>
    <InitialUnknown valueReference="207"/>
    <InitialUnknown valueReference="208"/>
    <InitialUnknown valueReference="209"/>
    <InitialUnknown valueReference="210"/>
    <InitialUnknown valueReference="211"/>
    <InitialUnknown valueReference="212"/>
    <InitialUnknown valueReference="213"/>
    <InitialUnknown valueReference="214" dependencies=""/>
    <InitialUnknown valueReference="215" dependencies=""/>
    <InitialUnknown valueReference="216" dependencies=""/>
    <InitialUnknown valueReference="217" dependencies=""/>
    <InitialUnknown valueReference="218" dependencies=""/>
    <InitialUnknown valueReference="219" dependencies=""/>
    <InitialUnknown valueReference="220"/>
    <InitialUnknown valueReference="221"/>
    <InitialUnknown valueReference="222"/>
    <InitialUnknown valueReference="230"/>
    <InitialUnknown valueReference="231"/>
    <InitialUnknown valueReference="232"/>
    <InitialUnknown valueReference="233"/>
    <InitialUnknown valueReference="234"/>
    <InitialUnknown valueReference="235"/>
    <InitialUnknown valueReference="300"/>
    <InitialUnknown valueReference="301"/>
    <InitialUnknown valueReference="302"/>
    <InitialUnknown valueReference="303"/>
    <InitialUnknown valueReference="304"/>
    <InitialUnknown valueReference="305"/>
    <InitialUnknown valueReference="306"/>
    <InitialUnknown valueReference="307"/>
    <InitialUnknown valueReference="308"/>
    <InitialUnknown valueReference="309"/>
    <InitialUnknown valueReference="310"/>
    <InitialUnknown valueReference="311"/>
  </ModelStructure>
</fmiModelDescription>
