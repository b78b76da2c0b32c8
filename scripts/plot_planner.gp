# gnuplot: planner benchmark plots. Usage: gnuplot -e "dir='results/planner'" plot_planner.gp
set terminal pngcairo size 900,560 font "Sans,11"
set grid
set key top left

set output dir."/j_vs_time.png"
set title "Best grasp quality vs time budget (median over objects and seeds; failures count as 0)"
set xlabel "time budget [ms]"
set ylabel "median J_{normalized} of the returned grasp"
set logscale x 2
set y2label "success rate"
set y2range [0:1.05]
set y2tics
set ytics nomirror
plot dir."/j_vs_time_optimize.dat" using 1:3 with linespoints lw 2 pt 7 title "optimize: J_n", \
     dir."/j_vs_time_random.dat" using 1:3 with linespoints lw 2 pt 5 title "random: J_n", \
     dir."/j_vs_time_optimize.dat" using 1:4 axes x1y2 with linespoints dt 2 pt 6 title "optimize: success", \
     dir."/j_vs_time_random.dat" using 1:4 axes x1y2 with linespoints dt 2 pt 4 title "random: success"

unset logscale x
unset y2label
unset y2tics
set ytics mirror
set output dir."/success_by_class.png"
set title "Equal time budget: accepted grasps and MuJoCo hold rate per object class"
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.8 border -1
set yrange [0:1.1]
set ylabel "rate"
set xlabel ""
set key top right
plot dir."/success_by_class.dat" using 2:xtic(1) title "optimize: accepted", \
     "" using 3 title "random: accepted", \
     "" using 4 title "optimize: held (of accepted)", \
     "" using 5 title "random: held (of accepted)"
