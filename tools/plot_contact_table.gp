# The Panda at the table (docs/contact.md, "A session at the table"): from the closed-loop CSV of
# apps/panda/panda_table.ini, the hand's push and the contact over time: the tool's height, the
# deepest penetration (mm), and the contact's total normal force against the hand's downward push
# and sideways pull (N). Usage, from the repository root:
#   ./build/bin/haptictwin-panda --config apps/panda/panda_table.ini --output-dir out
#   gnuplot -e "csv='out/panda_table.csv'; out='docs/img/contact_table.png'" tools/plot_contact_table.gp
if (!exists("csv")) csv = "out/panda_table.csv"
if (!exists("out")) out = "docs/img/contact_table.png"
set terminal pngcairo size 1100,900 font "sans,10"
set output out
set datafile separator ","
set key autotitle columnhead
set grid
set xlabel "t (s)"
set key top right
# columns by name (docs/csv-schema.md): the first row is the header
set multiplot layout 3,1 title "haptictwin-panda at the table of examples/cell.urdf: push down (1-3 s), hold, slide +y (5-8 s), lift (9-10.5 s)"
set ylabel "height (m)"
plot csv using "time_s":"p_RE_z" with lines lw 2 lc rgb "#1b9e77" title "tool tip z (p\\_RE\\_z)", \
     0.25 - 0.0374 with lines dt 2 lc rgb "black" title "tip z with the hand's face on the table top", \
     csv using "time_s":"p_RE_y" with lines lw 1 lc rgb "#7570b3" title "tool tip y (slide)"
set ylabel "penetration (mm)"
plot csv using "time_s":(column("contact_max_penetration_m") * 1e3) with lines lw 2 lc rgb "#d95f02" title "deepest penetration"
set ylabel "force (N)"
# the impact's peak is off the scale of the push: named in the key instead
stats csv using "contact_normal_force_N" nooutput
set yrange [-25:70]
set key title sprintf("impact peak %.0f N (off scale)", STATS_max)
plot csv using "time_s":"contact_normal_force_N" with lines lw 2 lc rgb "#d95f02" title "contact normal force (sum)", \
     csv using "time_s":(-column("f_F_H_z")) with lines lw 1 lc rgb "#1b9e77" title "hand's push down (-f\\_F\\_H\\_z)", \
     csv using "time_s":"f_F_H_y" with lines lw 1 lc rgb "#7570b3" title "hand's pull along y (f\\_F\\_H\\_y)"
unset multiplot
