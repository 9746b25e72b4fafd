# Print an optspec for argparse to handle cmd's options that are independent of any subcommand.
function __fish_fullcircle_global_optspecs
    string join \n design= review= json headless animate= frames= snapshot= gltf= size= angles= pose= map= view= compare= section= primitives notes= ellipsoid magnification= position-sigma= tolerances= benchmark-ui seconds= verbose correlation= cp= h/help V/version
end

function __fish_fullcircle_needs_command
    # Figure out if the current invocation already has a command.
    set -l cmd (commandline -opc)
    set -e cmd[1]
    argparse -s (__fish_fullcircle_global_optspecs) -- $cmd 2>/dev/null
    or return
    if set -q argv[1]
        # Also print the command, so this can be used to figure out what it is.
        echo $argv[1]
        return 1
    end
    return 0
end

function __fish_fullcircle_using_subcommand
    set -l cmd (__fish_fullcircle_needs_command)
    test -z "$cmd"
    and return 1
    contains -- $cmd[1] $argv
end

complete -c fullcircle -n "__fish_fullcircle_needs_command" -l design -d 'A TOML design file (default: the review\'s design, else the embedded default)' -r -F
complete -c fullcircle -n "__fish_fullcircle_needs_command" -l review -d 'A review file: its design, tolerance set, configuration, map and view are the defaults of every command; flags given explicitly win' -r -F
complete -c fullcircle -n "__fish_fullcircle_needs_command" -l animate -d 'Render the play path across the task section as an animated GIF (headless)' -r -F
complete -c fullcircle -n "__fish_fullcircle_needs_command" -l frames -d 'Frames of the animation [default: 60]' -r
complete -c fullcircle -n "__fish_fullcircle_needs_command" -l snapshot -d 'PNG file the headless mode writes' -r -F
complete -c fullcircle -n "__fish_fullcircle_needs_command" -l gltf -d 'Binary glTF 2.0 file (.glb) of the scene the headless mode writes (docs/cli.md "glTF")' -r -F
complete -c fullcircle -n "__fish_fullcircle_needs_command" -l size -d 'Image size WIDTHxHEIGHT for --snapshot [default: 1280x800]' -r
complete -c fullcircle -n "__fish_fullcircle_needs_command" -l angles -d 'Motor angles φ1,φ2,φ3 in degrees' -r
complete -c fullcircle -n "__fish_fullcircle_needs_command" -l pose -d 'Platform position x,y,z in mm' -r
complete -c fullcircle -n "__fish_fullcircle_needs_command" -l map -d 'Field on the workspace ring: alpha, phi, position or source:NAME [default: the review\'s, else alpha]' -r
complete -c fullcircle -n "__fish_fullcircle_needs_command" -l view -d 'Camera preset: iso, top, front or side [default: the review\'s, else iso]' -r
complete -c fullcircle -n "__fish_fullcircle_needs_command" -l compare -d 'A second design B to compare with (a design file, or a review whose design is B): the snapshot draws B as a ghost at the same pose and the ring as σ_B/σ_A' -r -F
complete -c fullcircle -n "__fish_fullcircle_needs_command" -l section -d 'A section cut PSI_DEG[,OFFSET_MM]: the plane through the Z axis at azimuth ψ, shifted by the offset; the far side removed, the cut solids capped (the snapshot)' -r
complete -c fullcircle -n "__fish_fullcircle_needs_command" -l notes -d 'The review\'s notes pinned in the snapshot and the glTF export: on or off [default: on]' -r
complete -c fullcircle -n "__fish_fullcircle_needs_command" -l magnification -d 'Magnification of the ellipsoid and the cone (µm drawn as µm × this)' -r
complete -c fullcircle -n "__fish_fullcircle_needs_command" -l position-sigma -d 'σ of the 33 position-only sources for the ellipsoid, µm or µrad' -r
complete -c fullcircle -n "__fish_fullcircle_needs_command" -l tolerances -d 'Tolerances file for the map (default: the review\'s set, else the certified optimum)' -r -F
complete -c fullcircle -n "__fish_fullcircle_needs_command" -l seconds -d 'Seconds the UI benchmark counts [default: 10]' -r
complete -c fullcircle -n "__fish_fullcircle_needs_command" -l correlation -d 'A TOML file with a [correlation] table of the orientation sources (docs/cli.md "Correlated errors"); it wins over the --tolerances file\'s and the review\'s' -r -F
complete -c fullcircle -n "__fish_fullcircle_needs_command" -l cp -d 'Process capability Cp: drawing tolerances are ±3·Cp·σ wherever tolerances are read or printed [default: the tolerance file\'s cp, else 1]' -r
complete -c fullcircle -n "__fish_fullcircle_needs_command" -l json -d 'Print one JSON object on stdout instead of tables'
complete -c fullcircle -n "__fish_fullcircle_needs_command" -l headless -d 'Render off-screen instead of opening a window (with --snapshot)'
complete -c fullcircle -n "__fish_fullcircle_needs_command" -l primitives -d 'Draw every part as its primitive, even where the design gives it a CAD mesh (the snapshot and the glTF export)'
complete -c fullcircle -n "__fish_fullcircle_needs_command" -l ellipsoid -d 'Draw the 3σ position-error ellipsoid at P and the 3σ(δα) tilt cone about the spindle (the snapshot), magnified --magnification times'
complete -c fullcircle -n "__fish_fullcircle_needs_command" -l benchmark-ui -d 'Open the window, sweep the dld12 slider for --seconds and print one JSON line of frame rates (docs/cli.md "The UI benchmark")'
complete -c fullcircle -n "__fish_fullcircle_needs_command" -l verbose -d 'Print more (the GPU adapter, timings) on stderr'
complete -c fullcircle -n "__fish_fullcircle_needs_command" -s h -l help -d 'Print help (see more with \'--help\')'
complete -c fullcircle -n "__fish_fullcircle_needs_command" -s V -l version -d 'Print version'
complete -c fullcircle -n "__fish_fullcircle_needs_command" -a "ik" -d 'Inverse kinematics of a pose'
complete -c fullcircle -n "__fish_fullcircle_needs_command" -a "clearance" -d 'Every checked couple of parts at one configuration (--angles or --pose, else the review\'s, else the start pose) with its distance and two closest points, closest first; or the couple --parts names'
complete -c fullcircle -n "__fish_fullcircle_needs_command" -a "fk" -d 'Forward kinematics of motor angles'
complete -c fullcircle -n "__fish_fullcircle_needs_command" -a "errmap" -d 'First-order error maps J_θ and J_r at one configuration'
complete -c fullcircle -n "__fish_fullcircle_needs_command" -a "contributions" -d 'The kinds\' shares of the variance at the worst node and over the ring; the worst-case stack beside 3σ RSS'
complete -c fullcircle -n "__fish_fullcircle_needs_command" -a "exact" -d 'Exact perturbed pose for given primitive errors'
complete -c fullcircle -n "__fish_fullcircle_needs_command" -a "sensitivity" -d 'Global sensitivity indices over the task section'
complete -c fullcircle -n "__fish_fullcircle_needs_command" -a "allocate" -d 'Tolerance allocation: the GA, the certified optimum, or both'
complete -c fullcircle -n "__fish_fullcircle_needs_command" -a "montecarlo" -d 'Monte Carlo check of an allocation through the exact solver'
complete -c fullcircle -n "__fish_fullcircle_needs_command" -a "assemble" -d 'Selective assembly of the parallelogram struts: measured struts paired into machines (--struts), or how loose matching lets the struts be (--plan); docs/model.md §16'
complete -c fullcircle -n "__fish_fullcircle_needs_command" -a "check-design" -d 'Validates a design file and reports the reachable share of its task section'
complete -c fullcircle -n "__fish_fullcircle_needs_command" -a "optimize-design" -d 'Searches the nominal dimensions for the smallest certified optimal tolerance cost'
complete -c fullcircle -n "__fish_fullcircle_needs_command" -a "calibrate" -d 'Kinematic calibration: identify the body-fixed errors from measurements, simulate a calibration of a known machine, or plan the poses to measure'
complete -c fullcircle -n "__fish_fullcircle_needs_command" -a "mechanism" -d 'Mechanism files (docs/mechanisms.md): the numeric engine\'s description of a mechanism'
complete -c fullcircle -n "__fish_fullcircle_needs_command" -a "completions" -d 'Prints the shell completion script for bash, zsh or fish (the package installs them; docs/cli.md "Packaging")'
complete -c fullcircle -n "__fish_fullcircle_needs_command" -a "man" -d 'Writes the man pages, fullcircle(1) and one per subcommand, as roff (without --out: the main page on stdout)'
complete -c fullcircle -n "__fish_fullcircle_needs_command" -a "report" -d 'Writes the review report: one self-contained HTML file'
complete -c fullcircle -n "__fish_fullcircle_needs_command" -a "help" -d 'Print this message or the help of the given subcommand(s)'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand ik" -l pose -d 'x,y,z of the platform point P, mm' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand ik" -l calibration -d 'A calibrated machine (calibrate --out): print the compensated motor angles' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand ik" -l mechanism -d 'A mechanism file (docs/mechanisms.md): the same report from the numeric engine (not with --design)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand ik" -l design -d 'A TOML design file (default: the review\'s design, else the embedded default)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand ik" -l review -d 'A review file: its design, tolerance set, configuration, map and view are the defaults of every command; flags given explicitly win' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand ik" -l correlation -d 'A TOML file with a [correlation] table of the orientation sources (docs/cli.md "Correlated errors"); it wins over the --tolerances file\'s and the review\'s' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand ik" -l cp -d 'Process capability Cp: drawing tolerances are ±3·Cp·σ wherever tolerances are read or printed [default: the tolerance file\'s cp, else 1]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand ik" -l json -d 'Print one JSON object on stdout instead of tables'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand ik" -l verbose -d 'Print more (the GPU adapter, timings) on stderr'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand ik" -s h -l help -d 'Print help'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand clearance" -l parts -d 'Two stable part ids A,B (docs/cli.md "CAD meshes"): that couple only' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand clearance" -l angles -d 'Motor angles φ1,φ2,φ3 in degrees' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand clearance" -l pose -d 'Platform position x,y,z in mm' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand clearance" -l design -d 'A TOML design file (default: the review\'s design, else the embedded default)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand clearance" -l review -d 'A review file: its design, tolerance set, configuration, map and view are the defaults of every command; flags given explicitly win' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand clearance" -l correlation -d 'A TOML file with a [correlation] table of the orientation sources (docs/cli.md "Correlated errors"); it wins over the --tolerances file\'s and the review\'s' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand clearance" -l cp -d 'Process capability Cp: drawing tolerances are ±3·Cp·σ wherever tolerances are read or printed [default: the tolerance file\'s cp, else 1]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand clearance" -l json -d 'Print one JSON object on stdout instead of tables'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand clearance" -l verbose -d 'Print more (the GPU adapter, timings) on stderr'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand clearance" -s h -l help -d 'Print help'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand fk" -l angles -d 'φ1,φ2,φ3, degrees' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand fk" -l mechanism -d 'A mechanism file (docs/mechanisms.md): the same report from the numeric engine (not with --design)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand fk" -l design -d 'A TOML design file (default: the review\'s design, else the embedded default)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand fk" -l review -d 'A review file: its design, tolerance set, configuration, map and view are the defaults of every command; flags given explicitly win' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand fk" -l correlation -d 'A TOML file with a [correlation] table of the orientation sources (docs/cli.md "Correlated errors"); it wins over the --tolerances file\'s and the review\'s' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand fk" -l cp -d 'Process capability Cp: drawing tolerances are ±3·Cp·σ wherever tolerances are read or printed [default: the tolerance file\'s cp, else 1]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand fk" -l json -d 'Print one JSON object on stdout instead of tables'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand fk" -l verbose -d 'Print more (the GPU adapter, timings) on stderr'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand fk" -s h -l help -d 'Print help'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand errmap" -l pose -d 'x,y,z of the platform point P, mm' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand errmap" -l tolerances -d 'A tolerance set: adds the position error\'s covariance and its 3σ ellipsoid' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand errmap" -l position-sigma -d 'σ of the 33 position-only sources for the covariance, µm or µrad' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand errmap" -l mechanism -d 'A mechanism file (docs/mechanisms.md): the same report from the numeric engine (not with --design)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand errmap" -l design -d 'A TOML design file (default: the review\'s design, else the embedded default)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand errmap" -l review -d 'A review file: its design, tolerance set, configuration, map and view are the defaults of every command; flags given explicitly win' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand errmap" -l correlation -d 'A TOML file with a [correlation] table of the orientation sources (docs/cli.md "Correlated errors"); it wins over the --tolerances file\'s and the review\'s' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand errmap" -l cp -d 'Process capability Cp: drawing tolerances are ±3·Cp·σ wherever tolerances are read or printed [default: the tolerance file\'s cp, else 1]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand errmap" -l json -d 'Print one JSON object on stdout instead of tables'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand errmap" -l verbose -d 'Print more (the GPU adapter, timings) on stderr'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand errmap" -s h -l help -d 'Print help'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand contributions" -l tolerances -d 'Tolerances (default: the review\'s set, else the certified optimum)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand contributions" -l grid -d 'Grid NRxNZ over the task section' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand contributions" -l design -d 'A TOML design file (default: the review\'s design, else the embedded default)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand contributions" -l review -d 'A review file: its design, tolerance set, configuration, map and view are the defaults of every command; flags given explicitly win' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand contributions" -l correlation -d 'A TOML file with a [correlation] table of the orientation sources (docs/cli.md "Correlated errors"); it wins over the --tolerances file\'s and the review\'s' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand contributions" -l cp -d 'Process capability Cp: drawing tolerances are ±3·Cp·σ wherever tolerances are read or printed [default: the tolerance file\'s cp, else 1]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand contributions" -l csv -d 'Print the shares as CSV instead of a table'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand contributions" -l json -d 'Print one JSON object on stdout instead of tables'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand contributions" -l verbose -d 'Print more (the GPU adapter, timings) on stderr'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand contributions" -s h -l help -d 'Print help'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand exact" -l pose -d 'x,y,z of the platform point P, mm' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand exact" -l errors -d 'Primitive errors, TOML or JSON (µm, µrad, local frame)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand exact" -l calibration -d 'A calibrated machine (calibrate --out) instead of --errors: its body-fixed primitives at this pose' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand exact" -l design -d 'A TOML design file (default: the review\'s design, else the embedded default)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand exact" -l review -d 'A review file: its design, tolerance set, configuration, map and view are the defaults of every command; flags given explicitly win' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand exact" -l correlation -d 'A TOML file with a [correlation] table of the orientation sources (docs/cli.md "Correlated errors"); it wins over the --tolerances file\'s and the review\'s' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand exact" -l cp -d 'Process capability Cp: drawing tolerances are ±3·Cp·σ wherever tolerances are read or printed [default: the tolerance file\'s cp, else 1]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand exact" -l json -d 'Print one JSON object on stdout instead of tables'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand exact" -l verbose -d 'Print more (the GPU adapter, timings) on stderr'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand exact" -s h -l help -d 'Print help'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand sensitivity" -l grid -d 'Grid NRxNZ over the task section' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand sensitivity" -l design -d 'A TOML design file (default: the review\'s design, else the embedded default)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand sensitivity" -l review -d 'A review file: its design, tolerance set, configuration, map and view are the defaults of every command; flags given explicitly win' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand sensitivity" -l correlation -d 'A TOML file with a [correlation] table of the orientation sources (docs/cli.md "Correlated errors"); it wins over the --tolerances file\'s and the review\'s' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand sensitivity" -l cp -d 'Process capability Cp: drawing tolerances are ±3·Cp·σ wherever tolerances are read or printed [default: the tolerance file\'s cp, else 1]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand sensitivity" -l csv -d 'Print the indices as CSV instead of a table'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand sensitivity" -l json -d 'Print one JSON object on stdout instead of tables'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand sensitivity" -l verbose -d 'Print more (the GPU adapter, timings) on stderr'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand sensitivity" -s h -l help -d 'Print help'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand allocate" -l method -r -f -a "ga\t''
optimum\t''
both\t''"
complete -c fullcircle -n "__fish_fullcircle_using_subcommand allocate" -l seed -d 'GA seed' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand allocate" -l grid -d 'Grid NRxNZ over the task section' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand allocate" -l tolerances -d 'Evaluate this tolerance set instead of allocating (TOML, [tolerance] or [sigma])' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand allocate" -l population -d 'GA population size' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand allocate" -l generations -d 'GA generations' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand allocate" -l design -d 'A TOML design file (default: the review\'s design, else the embedded default)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand allocate" -l review -d 'A review file: its design, tolerance set, configuration, map and view are the defaults of every command; flags given explicitly win' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand allocate" -l correlation -d 'A TOML file with a [correlation] table of the orientation sources (docs/cli.md "Correlated errors"); it wins over the --tolerances file\'s and the review\'s' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand allocate" -l cp -d 'Process capability Cp: drawing tolerances are ±3·Cp·σ wherever tolerances are read or printed [default: the tolerance file\'s cp, else 1]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand allocate" -l csv -d 'Print the tolerances as CSV instead of a table'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand allocate" -l json -d 'Print one JSON object on stdout instead of tables'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand allocate" -l verbose -d 'Print more (the GPU adapter, timings) on stderr'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand allocate" -s h -l help -d 'Print help'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand montecarlo" -l samples -d 'Number of samples' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand montecarlo" -l seed -d 'Seed of the random streams' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand montecarlo" -l grid -d 'Grid NRxNZ of nodes' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand montecarlo" -l tolerances -d 'Tolerances to check (default: the review\'s set, else the certified optimum)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand montecarlo" -l distribution -d 'Distribution of every kind: normal, uniform, triangular or truncnormal (a tolerance file\'s [distribution] table wins)' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand montecarlo" -l design -d 'A TOML design file (default: the review\'s design, else the embedded default)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand montecarlo" -l review -d 'A review file: its design, tolerance set, configuration, map and view are the defaults of every command; flags given explicitly win' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand montecarlo" -l correlation -d 'A TOML file with a [correlation] table of the orientation sources (docs/cli.md "Correlated errors"); it wins over the --tolerances file\'s and the review\'s' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand montecarlo" -l cp -d 'Process capability Cp: drawing tolerances are ±3·Cp·σ wherever tolerances are read or printed [default: the tolerance file\'s cp, else 1]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand montecarlo" -l csv -d 'Print the figures as CSV instead of a table'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand montecarlo" -l json -d 'Print one JSON object on stdout instead of tables'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand montecarlo" -l verbose -d 'Print more (the GPU adapter, timings) on stderr'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand montecarlo" -s h -l help -d 'Print help'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand assemble" -l struts -d 'The measured struts (CSV: id, chain = 12 or 3, length_mm or deviation_um) [default: the review\'s [assembly] struts]' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand assemble" -l machines -d 'Machines to build [default: the review\'s, else the most the file allows]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand assemble" -l objective -d 'What the pairing minimises: max (the largest |Δld|) or rss (Σ Δld²) [default: the review\'s, else rss]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand assemble" -l tolerances -d 'Tolerances the machines are judged with and the plan allocates from (default: the review\'s set, else the certified optimum)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand assemble" -l samples -d 'Monte Carlo samples a machine (0: none) [default: 2000]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand assemble" -l seed -d 'Seed of the random streams (the machines\' Monte Carlo, the plan\'s batches)' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand assemble" -l grid -d 'Grid NRxNZ of the worst node' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand assemble" -l out -d 'Write the assignment as CSV (machine,chain,strut_a,strut_b,dld_um,dla_um)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand assemble" -l batch -d 'Plan: struts measured in a batch [default: the review\'s, else 24]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand assemble" -l spares -d 'Plan: the share of a batch that may be spare, a number or a fraction such as 1/6 [default: the review\'s, else 1/6]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand assemble" -l u-um -d 'Plan: the measurement\'s standard uncertainty, µm [default: the review\'s, else 0]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand assemble" -l batches -d 'Plan: batches simulated [default: 2000]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand assemble" -l design -d 'A TOML design file (default: the review\'s design, else the embedded default)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand assemble" -l review -d 'A review file: its design, tolerance set, configuration, map and view are the defaults of every command; flags given explicitly win' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand assemble" -l correlation -d 'A TOML file with a [correlation] table of the orientation sources (docs/cli.md "Correlated errors"); it wins over the --tolerances file\'s and the review\'s' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand assemble" -l cp -d 'Process capability Cp: drawing tolerances are ±3·Cp·σ wherever tolerances are read or printed [default: the tolerance file\'s cp, else 1]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand assemble" -l plan -d 'Plan instead: the largest strut σ matched pairs allow, against random pairing'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand assemble" -l json -d 'Print one JSON object on stdout instead of tables'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand assemble" -l verbose -d 'Print more (the GPU adapter, timings) on stderr'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand assemble" -s h -l help -d 'Print help'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand check-design" -l grid -d 'Grid NRxNZ for the reachability check' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand check-design" -l design -d 'A TOML design file (default: the review\'s design, else the embedded default)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand check-design" -l review -d 'A review file: its design, tolerance set, configuration, map and view are the defaults of every command; flags given explicitly win' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand check-design" -l correlation -d 'A TOML file with a [correlation] table of the orientation sources (docs/cli.md "Correlated errors"); it wins over the --tolerances file\'s and the review\'s' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand check-design" -l cp -d 'Process capability Cp: drawing tolerances are ±3·Cp·σ wherever tolerances are read or printed [default: the tolerance file\'s cp, else 1]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand check-design" -l json -d 'Print one JSON object on stdout instead of tables'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand check-design" -l verbose -d 'Print more (the GPU adapter, timings) on stderr'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand check-design" -s h -l help -d 'Print help'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand optimize-design" -l vary -d 'Comma-separated dimensions to vary [default: all nine]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand optimize-design" -l range -d '± this percentage of the start value' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand optimize-design" -l grid -d 'Grid NRxNZ of the search (the best design is checked on 71x41)' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand optimize-design" -l clearance -d 'Parts closer than this (mm) interfere' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand optimize-design" -l seed -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand optimize-design" -l evaluations -d 'Evaluations of the search' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand optimize-design" -l out -d 'Write the best design as a design file' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand optimize-design" -l design -d 'A TOML design file (default: the review\'s design, else the embedded default)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand optimize-design" -l review -d 'A review file: its design, tolerance set, configuration, map and view are the defaults of every command; flags given explicitly win' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand optimize-design" -l correlation -d 'A TOML file with a [correlation] table of the orientation sources (docs/cli.md "Correlated errors"); it wins over the --tolerances file\'s and the review\'s' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand optimize-design" -l cp -d 'Process capability Cp: drawing tolerances are ±3·Cp·σ wherever tolerances are read or printed [default: the tolerance file\'s cp, else 1]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand optimize-design" -l json -d 'Print one JSON object on stdout instead of tables'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand optimize-design" -l verbose -d 'Print more (the GPU adapter, timings) on stderr'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand optimize-design" -s h -l help -d 'Print help'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand calibrate" -l measurements -d 'Measurements CSV: phi1_deg,phi2_deg,phi3_deg,x_mm,y_mm,z_mm [default: the review\'s [calibration] measurements]' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand calibrate" -l seed -d 'Seed of the simulated machine, its noise and the plan\'s random comparison' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand calibrate" -l poses -d 'Poses of the simulation [default: 60, a 10x6 grid]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand calibrate" -l noise -d 'Gaussian noise of the simulated measurements, µm per coordinate [default: 0]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand calibrate" -l plan -d 'Plan N poses (D-optimal) and write them as a measurement template' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand calibrate" -l grid -d 'Candidate grid NRxNZ of the plan [default: 36x21]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand calibrate" -l out -d 'Write the calibrated machine (TOML), or the plan\'s template (CSV)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand calibrate" -l save-measurements -d 'With --simulate: also write the simulated measurements as a measurements CSV' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand calibrate" -l columns -d 'A foreign header\'s names: phi1=NAME,phi2=NAME,phi3=NAME,x=NAME,y=NAME,z=NAME [,u=NAME | ,ux=NAME,uy=NAME,uz=NAME][,id=NAME]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand calibrate" -l length-unit -d 'Unit of x, y, z in the measurements: mm, m or in [default: mm]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand calibrate" -l angle-unit -d 'Unit of the motor angles in the measurements: deg or rad [default: deg]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand calibrate" -l u-unit -d 'Unit of an uncertainty column mapped by --columns (u=NAME, ux=NAME …): um, mm, m or in [default: um]. The contract\'s own columns carry theirs in the name (u_um, u_mm)' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand calibrate" -l robust -d 'The outlier rule: on (set gross errors aside and fit again) or off [default: on, or the review\'s]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand calibrate" -l outliers -d 'With --simulate: this many poses get a gross error of 1 mm in a random direction' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand calibrate" -l validate -d 'Held-out measurements (read as --measurements is), not used in the fit: the nominal and the calibrated machine against them' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand calibrate" -l validate-poses -d 'With --simulate: this many extra random poses measured and held out' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand calibrate" -l prior -d 'A prior on the 60 primitives: UM,URAD (σ of the lengths and the angles), auto (chosen by 5-fold cross-validation) or none [default: none, or the review\'s]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand calibrate" -l design -d 'A TOML design file (default: the review\'s design, else the embedded default)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand calibrate" -l review -d 'A review file: its design, tolerance set, configuration, map and view are the defaults of every command; flags given explicitly win' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand calibrate" -l correlation -d 'A TOML file with a [correlation] table of the orientation sources (docs/cli.md "Correlated errors"); it wins over the --tolerances file\'s and the review\'s' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand calibrate" -l cp -d 'Process capability Cp: drawing tolerances are ±3·Cp·σ wherever tolerances are read or printed [default: the tolerance file\'s cp, else 1]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand calibrate" -l register -d 'Identify the measuring frame\'s rigid transform too'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand calibrate" -l simulate -d 'Measure a random known machine (±20 µm / µrad) and calibrate it'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand calibrate" -l json -d 'Print one JSON object on stdout instead of tables'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand calibrate" -l verbose -d 'Print more (the GPU adapter, timings) on stderr'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand calibrate" -s h -l help -d 'Print help'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand mechanism; and not __fish_seen_subcommand_from export help" -l design -d 'A TOML design file (default: the review\'s design, else the embedded default)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand mechanism; and not __fish_seen_subcommand_from export help" -l review -d 'A review file: its design, tolerance set, configuration, map and view are the defaults of every command; flags given explicitly win' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand mechanism; and not __fish_seen_subcommand_from export help" -l correlation -d 'A TOML file with a [correlation] table of the orientation sources (docs/cli.md "Correlated errors"); it wins over the --tolerances file\'s and the review\'s' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand mechanism; and not __fish_seen_subcommand_from export help" -l cp -d 'Process capability Cp: drawing tolerances are ±3·Cp·σ wherever tolerances are read or printed [default: the tolerance file\'s cp, else 1]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand mechanism; and not __fish_seen_subcommand_from export help" -l json -d 'Print one JSON object on stdout instead of tables'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand mechanism; and not __fish_seen_subcommand_from export help" -l verbose -d 'Print more (the GPU adapter, timings) on stderr'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand mechanism; and not __fish_seen_subcommand_from export help" -s h -l help -d 'Print help'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand mechanism; and not __fish_seen_subcommand_from export help" -f -a "export" -d 'Writes the mechanism file of the design (--design, else the review\'s, else the embedded default): docs/model.md\'s geometry, its 60 primitives and 48 sources'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand mechanism; and not __fish_seen_subcommand_from export help" -f -a "help" -d 'Print this message or the help of the given subcommand(s)'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand mechanism; and __fish_seen_subcommand_from export" -l out -d 'The file to write (atomically) [default: stdout]' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand mechanism; and __fish_seen_subcommand_from export" -l design -d 'A TOML design file (default: the review\'s design, else the embedded default)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand mechanism; and __fish_seen_subcommand_from export" -l review -d 'A review file: its design, tolerance set, configuration, map and view are the defaults of every command; flags given explicitly win' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand mechanism; and __fish_seen_subcommand_from export" -l correlation -d 'A TOML file with a [correlation] table of the orientation sources (docs/cli.md "Correlated errors"); it wins over the --tolerances file\'s and the review\'s' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand mechanism; and __fish_seen_subcommand_from export" -l cp -d 'Process capability Cp: drawing tolerances are ±3·Cp·σ wherever tolerances are read or printed [default: the tolerance file\'s cp, else 1]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand mechanism; and __fish_seen_subcommand_from export" -l json -d 'Print one JSON object on stdout instead of tables'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand mechanism; and __fish_seen_subcommand_from export" -l verbose -d 'Print more (the GPU adapter, timings) on stderr'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand mechanism; and __fish_seen_subcommand_from export" -s h -l help -d 'Print help'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand mechanism; and __fish_seen_subcommand_from help" -f -a "export" -d 'Writes the mechanism file of the design (--design, else the review\'s, else the embedded default): docs/model.md\'s geometry, its 60 primitives and 48 sources'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand mechanism; and __fish_seen_subcommand_from help" -f -a "help" -d 'Print this message or the help of the given subcommand(s)'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand completions" -l design -d 'A TOML design file (default: the review\'s design, else the embedded default)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand completions" -l review -d 'A review file: its design, tolerance set, configuration, map and view are the defaults of every command; flags given explicitly win' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand completions" -l correlation -d 'A TOML file with a [correlation] table of the orientation sources (docs/cli.md "Correlated errors"); it wins over the --tolerances file\'s and the review\'s' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand completions" -l cp -d 'Process capability Cp: drawing tolerances are ±3·Cp·σ wherever tolerances are read or printed [default: the tolerance file\'s cp, else 1]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand completions" -l json -d 'Print one JSON object on stdout instead of tables'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand completions" -l verbose -d 'Print more (the GPU adapter, timings) on stderr'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand completions" -s h -l help -d 'Print help'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand man" -l out -d 'The folder to write fullcircle.1 and fullcircle-SUB.1 into (it must exist)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand man" -l design -d 'A TOML design file (default: the review\'s design, else the embedded default)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand man" -l review -d 'A review file: its design, tolerance set, configuration, map and view are the defaults of every command; flags given explicitly win' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand man" -l correlation -d 'A TOML file with a [correlation] table of the orientation sources (docs/cli.md "Correlated errors"); it wins over the --tolerances file\'s and the review\'s' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand man" -l cp -d 'Process capability Cp: drawing tolerances are ±3·Cp·σ wherever tolerances are read or printed [default: the tolerance file\'s cp, else 1]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand man" -l json -d 'Print one JSON object on stdout instead of tables'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand man" -l verbose -d 'Print more (the GPU adapter, timings) on stderr'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand man" -s h -l help -d 'Print help'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand report" -l out -d 'The HTML file to write (its folder must exist)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand report" -l xlsx -d 'The workbook of the report\'s tables to write (.xlsx; its folder must exist)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand report" -l grid -d 'Grid NRxNZ of the analyses' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand report" -l samples -d 'Monte Carlo samples' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand report" -l seed -d 'Seed of the GA and the Monte Carlo run' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand report" -l frames -d 'Frames of the play path\'s animation' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand report" -l design -d 'A TOML design file (default: the review\'s design, else the embedded default)' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand report" -l review -d 'A review file: its design, tolerance set, configuration, map and view are the defaults of every command; flags given explicitly win' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand report" -l correlation -d 'A TOML file with a [correlation] table of the orientation sources (docs/cli.md "Correlated errors"); it wins over the --tolerances file\'s and the review\'s' -r -F
complete -c fullcircle -n "__fish_fullcircle_using_subcommand report" -l cp -d 'Process capability Cp: drawing tolerances are ±3·Cp·σ wherever tolerances are read or printed [default: the tolerance file\'s cp, else 1]' -r
complete -c fullcircle -n "__fish_fullcircle_using_subcommand report" -l json -d 'Print one JSON object on stdout instead of tables'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand report" -l verbose -d 'Print more (the GPU adapter, timings) on stderr'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand report" -s h -l help -d 'Print help'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand help; and not __fish_seen_subcommand_from ik clearance fk errmap contributions exact sensitivity allocate montecarlo assemble check-design optimize-design calibrate mechanism completions man report help" -f -a "ik" -d 'Inverse kinematics of a pose'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand help; and not __fish_seen_subcommand_from ik clearance fk errmap contributions exact sensitivity allocate montecarlo assemble check-design optimize-design calibrate mechanism completions man report help" -f -a "clearance" -d 'Every checked couple of parts at one configuration (--angles or --pose, else the review\'s, else the start pose) with its distance and two closest points, closest first; or the couple --parts names'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand help; and not __fish_seen_subcommand_from ik clearance fk errmap contributions exact sensitivity allocate montecarlo assemble check-design optimize-design calibrate mechanism completions man report help" -f -a "fk" -d 'Forward kinematics of motor angles'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand help; and not __fish_seen_subcommand_from ik clearance fk errmap contributions exact sensitivity allocate montecarlo assemble check-design optimize-design calibrate mechanism completions man report help" -f -a "errmap" -d 'First-order error maps J_θ and J_r at one configuration'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand help; and not __fish_seen_subcommand_from ik clearance fk errmap contributions exact sensitivity allocate montecarlo assemble check-design optimize-design calibrate mechanism completions man report help" -f -a "contributions" -d 'The kinds\' shares of the variance at the worst node and over the ring; the worst-case stack beside 3σ RSS'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand help; and not __fish_seen_subcommand_from ik clearance fk errmap contributions exact sensitivity allocate montecarlo assemble check-design optimize-design calibrate mechanism completions man report help" -f -a "exact" -d 'Exact perturbed pose for given primitive errors'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand help; and not __fish_seen_subcommand_from ik clearance fk errmap contributions exact sensitivity allocate montecarlo assemble check-design optimize-design calibrate mechanism completions man report help" -f -a "sensitivity" -d 'Global sensitivity indices over the task section'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand help; and not __fish_seen_subcommand_from ik clearance fk errmap contributions exact sensitivity allocate montecarlo assemble check-design optimize-design calibrate mechanism completions man report help" -f -a "allocate" -d 'Tolerance allocation: the GA, the certified optimum, or both'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand help; and not __fish_seen_subcommand_from ik clearance fk errmap contributions exact sensitivity allocate montecarlo assemble check-design optimize-design calibrate mechanism completions man report help" -f -a "montecarlo" -d 'Monte Carlo check of an allocation through the exact solver'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand help; and not __fish_seen_subcommand_from ik clearance fk errmap contributions exact sensitivity allocate montecarlo assemble check-design optimize-design calibrate mechanism completions man report help" -f -a "assemble" -d 'Selective assembly of the parallelogram struts: measured struts paired into machines (--struts), or how loose matching lets the struts be (--plan); docs/model.md §16'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand help; and not __fish_seen_subcommand_from ik clearance fk errmap contributions exact sensitivity allocate montecarlo assemble check-design optimize-design calibrate mechanism completions man report help" -f -a "check-design" -d 'Validates a design file and reports the reachable share of its task section'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand help; and not __fish_seen_subcommand_from ik clearance fk errmap contributions exact sensitivity allocate montecarlo assemble check-design optimize-design calibrate mechanism completions man report help" -f -a "optimize-design" -d 'Searches the nominal dimensions for the smallest certified optimal tolerance cost'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand help; and not __fish_seen_subcommand_from ik clearance fk errmap contributions exact sensitivity allocate montecarlo assemble check-design optimize-design calibrate mechanism completions man report help" -f -a "calibrate" -d 'Kinematic calibration: identify the body-fixed errors from measurements, simulate a calibration of a known machine, or plan the poses to measure'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand help; and not __fish_seen_subcommand_from ik clearance fk errmap contributions exact sensitivity allocate montecarlo assemble check-design optimize-design calibrate mechanism completions man report help" -f -a "mechanism" -d 'Mechanism files (docs/mechanisms.md): the numeric engine\'s description of a mechanism'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand help; and not __fish_seen_subcommand_from ik clearance fk errmap contributions exact sensitivity allocate montecarlo assemble check-design optimize-design calibrate mechanism completions man report help" -f -a "completions" -d 'Prints the shell completion script for bash, zsh or fish (the package installs them; docs/cli.md "Packaging")'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand help; and not __fish_seen_subcommand_from ik clearance fk errmap contributions exact sensitivity allocate montecarlo assemble check-design optimize-design calibrate mechanism completions man report help" -f -a "man" -d 'Writes the man pages, fullcircle(1) and one per subcommand, as roff (without --out: the main page on stdout)'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand help; and not __fish_seen_subcommand_from ik clearance fk errmap contributions exact sensitivity allocate montecarlo assemble check-design optimize-design calibrate mechanism completions man report help" -f -a "report" -d 'Writes the review report: one self-contained HTML file'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand help; and not __fish_seen_subcommand_from ik clearance fk errmap contributions exact sensitivity allocate montecarlo assemble check-design optimize-design calibrate mechanism completions man report help" -f -a "help" -d 'Print this message or the help of the given subcommand(s)'
complete -c fullcircle -n "__fish_fullcircle_using_subcommand help; and __fish_seen_subcommand_from mechanism" -f -a "export" -d 'Writes the mechanism file of the design (--design, else the review\'s, else the embedded default): docs/model.md\'s geometry, its 60 primitives and 48 sources'
