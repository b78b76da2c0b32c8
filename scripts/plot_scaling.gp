# gnuplot: scaling plots. Usage: gnuplot -e "dir='results/scaling'" plot_scaling.gp
set terminal pngcairo size 800,500 font "Sans,11"
set grid
set key off

set output dir."/mesh_size.png"
set title "Contact query (3 rays + ray shooting) vs mesh size, median CPU time"
set xlabel "triangles"
set ylabel "CPU time per query [us]"
set yrange [0:*]
set logscale x
plot dir."/mesh_size.dat" using 1:2 with linespoints lw 2 pt 7

unset logscale x
set output dir."/cone_edges.png"
set title "Ray-shooting force-closure test (3 contacts) vs friction-cone edges, median CPU time"
set xlabel "cone edges m"
set ylabel "CPU time per test [us]"
set yrange [0:*]
plot dir."/cone_edges.dat" using 1:2 with linespoints lw 2 pt 7
