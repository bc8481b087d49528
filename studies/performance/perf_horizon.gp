# Draws studies/performance/figures/perf_horizon.png from figures/perf_horizon.dat beside it
# (written by studies/performance/perf_horizon_study.py); run from the repository root.
set terminal pngcairo size 1000,420 font ",10"
set output "studies/performance/figures/perf_horizon.png"
set multiplot layout 1,2 title "ENMPC: switching against tracking for control horizons Nu = 1..5"
set xlabel "transitions per second (3 legs)"
set ylabel "RMS speed error after the ramp [m/s]"
set key bottom left
set yrange [0:*]
set xrange [0:*]
set grid
set title "2 m/s"
plot "studies/performance/figures/perf_horizon.dat" index 0 using 5:6 with points pt 7 ps 1.4 title "paper weights (Pj = 1)", \
     "" index 0 using 5:6:(sprintf("%d", $3)) with labels offset 0.8,0.6 notitle, \
     "" index 2 using 5:6 with points pt 5 ps 1.4 title "Pj tuned for equal error", \
     "" index 2 using 5:6:(sprintf("%d", $3)) with labels offset 0.8,-0.6 notitle
set title "0.1 m/s"
plot "studies/performance/figures/perf_horizon.dat" index 1 using 5:6 with points pt 7 ps 1.4 title "paper weights (Pj = 1)", \
     "" index 1 using 5:6:(sprintf("%d", $3)) with labels offset 0.8,0.6 notitle, \
     "" index 3 using 5:6 with points pt 5 ps 1.4 title "Pj tuned for equal error", \
     "" index 3 using 5:6:(sprintf("%d", $3)) with labels offset 0.8,-0.6 notitle
unset multiplot
