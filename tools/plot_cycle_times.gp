# Cycle-time distributions of bench_engines (docs/performance.md): for each built-in model, the
# fraction of control cycles that take longer than t, per engine, free motion (dashed) and with
# stops held (solid). Usage:
#   HAPTICTWIN_BENCH_DIST=/tmp/dist ./build/bin/bench_engines
#   gnuplot -e "dir='/tmp/dist'; out='docs/img/cycle_times.png'" tools/plot_cycle_times.gp
if (!exists("dir")) dir = "/tmp/dist"
if (!exists("out")) out = "docs/img/cycle_times.png"
set terminal pngcairo size 1400,1000 font "sans,11"
set output out
set datafile separator ","
set logscale xy
set format y "10^{%T}"
set xrange [0.5:2000]
set yrange [1e-6:1.5]
set grid xtics ytics mxtics
set xlabel "cycle time t (us)"
set ylabel "fraction of cycles longer than t"
set key top right
engines = "mujoco simbody simbody-stepper reference"
colors = "#1b9e77 #d95f02 #7570b3 #e7298a"
set multiplot layout 2,2 title "One control cycle at dt = 1 ms (bench\\_engines)"
do for [model in "panda ur16e scara excavator"] {
  set title model
  plot for [i=1:words(engines)] sprintf("%s/%s_%s_limits.csv", dir, word(engines,i), model) \
         using 2:1 skip 1 with lines lw 2 lc rgb word(colors,i) title word(engines,i)." (limits)", \
       for [i=1:words(engines)] sprintf("%s/%s_%s_free.csv", dir, word(engines,i), model) \
         using 2:1 skip 1 with lines lw 1 dt 2 lc rgb word(colors,i) title word(engines,i)." (free)"
}
unset multiplot
