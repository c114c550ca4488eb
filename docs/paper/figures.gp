# Drawn by twr-paper; rerun with: cd docs/paper && gnuplot figures.gp
reset
set datafile separator ','
set terminal pngcairo size 900,800 font ',11'
set output 'fig2_paths_low_damping.png'
set title 'Fig. 2: paths, low damping (1a, 1b, 1c)'
set xlabel 'x [m]'
set ylabel 'y [m]'
set size ratio -1
set key outside right
set grid
plot \
  'paper_1a.csv' skip 1 every 2::0 using 4:5 with lines lw 3 lc rgb 'black' title 'B (reference)', \
  'paper_1a.csv' skip 1 every 2::1 using 4:5 with lines lw 2 title 'A, 1a', \
  'paper_1b.csv' skip 1 every 2::1 using 4:5 with lines lw 2 title 'A, 1b', \
  'paper_1c.csv' skip 1 every 2::1 using 4:5 with lines lw 2 title 'A, 1c'
reset
set datafile separator ','
set terminal pngcairo size 900,1000 font ',11'
set output 'fig3_errors_low_damping.png'
set multiplot layout 3,1 title 'Fig. 3: posture errors, low damping'
set grid
set key right
set lmargin 12
set rmargin 14
set xrange [0:*]
set ylabel 'x_e [m]'
unset xlabel
plot 'paper_1a.csv' skip 1 every 2::1 using 1:9 with lines lw 2 title '1a', \
  'paper_1b.csv' skip 1 every 2::1 using 1:9 with lines lw 2 title '1b', \
  'paper_1c.csv' skip 1 every 2::1 using 1:9 with lines lw 2 title '1c'
set ylabel 'y_e [m]'
unset xlabel
plot 'paper_1a.csv' skip 1 every 2::1 using 1:10 with lines lw 2 title '1a', \
  'paper_1b.csv' skip 1 every 2::1 using 1:10 with lines lw 2 title '1b', \
  'paper_1c.csv' skip 1 every 2::1 using 1:10 with lines lw 2 title '1c'
set ylabel '{/Symbol y}_e [rad]'
set xlabel 't [s]'
plot 'paper_1a.csv' skip 1 every 2::1 using 1:11 with lines lw 2 title '1a', \
  'paper_1b.csv' skip 1 every 2::1 using 1:11 with lines lw 2 title '1b', \
  'paper_1c.csv' skip 1 every 2::1 using 1:11 with lines lw 2 title '1c'
unset multiplot
reset
set datafile separator ','
set terminal pngcairo size 900,800 font ',11'
set output 'fig4_paths_high_damping.png'
set title 'Fig. 4: paths, high damping (2a, 2b, 2c) vs 1b'
set xlabel 'x [m]'
set ylabel 'y [m]'
set size ratio -1
set key outside right
set grid
plot \
  'paper_1b.csv' skip 1 every 2::0 using 4:5 with lines lw 3 lc rgb 'black' title 'B (reference)', \
  'paper_1b.csv' skip 1 every 2::1 using 4:5 with lines lw 2 title 'A, 1b', \
  'paper_2a.csv' skip 1 every 2::1 using 4:5 with lines lw 2 title 'A, 2a', \
  'paper_2b.csv' skip 1 every 2::1 using 4:5 with lines lw 2 title 'A, 2b', \
  'paper_2c.csv' skip 1 every 2::1 using 4:5 with lines lw 2 title 'A, 2c'
reset
set datafile separator ','
set terminal pngcairo size 900,1000 font ',11'
set output 'fig5_errors_high_damping.png'
set multiplot layout 3,1 title 'Fig. 5: posture errors, high damping vs 1b'
set grid
set key right
set lmargin 12
set rmargin 14
set xrange [0:*]
set ylabel 'x_e [m]'
unset xlabel
plot 'paper_1b.csv' skip 1 every 2::1 using 1:9 with lines lw 2 title '1b', \
  'paper_2a.csv' skip 1 every 2::1 using 1:9 with lines lw 2 title '2a', \
  'paper_2b.csv' skip 1 every 2::1 using 1:9 with lines lw 2 title '2b', \
  'paper_2c.csv' skip 1 every 2::1 using 1:9 with lines lw 2 title '2c'
set ylabel 'y_e [m]'
unset xlabel
plot 'paper_1b.csv' skip 1 every 2::1 using 1:10 with lines lw 2 title '1b', \
  'paper_2a.csv' skip 1 every 2::1 using 1:10 with lines lw 2 title '2a', \
  'paper_2b.csv' skip 1 every 2::1 using 1:10 with lines lw 2 title '2b', \
  'paper_2c.csv' skip 1 every 2::1 using 1:10 with lines lw 2 title '2c'
set ylabel '{/Symbol y}_e [rad]'
set xlabel 't [s]'
plot 'paper_1b.csv' skip 1 every 2::1 using 1:11 with lines lw 2 title '1b', \
  'paper_2a.csv' skip 1 every 2::1 using 1:11 with lines lw 2 title '2a', \
  'paper_2b.csv' skip 1 every 2::1 using 1:11 with lines lw 2 title '2b', \
  'paper_2c.csv' skip 1 every 2::1 using 1:11 with lines lw 2 title '2c'
unset multiplot
reset
set datafile separator ','
set terminal pngcairo size 900,800 font ',11'
set output 'fig6_paths_gas.png'
set title 'Fig. 6: paths, GAS (3a, 3b, 3c) vs LAS 2c'
set xlabel 'x [m]'
set ylabel 'y [m]'
set size ratio -1
set key outside right
set grid
plot \
  'paper_2c.csv' skip 1 every 2::0 using 4:5 with lines lw 3 lc rgb 'black' title 'B (reference)', \
  'paper_2c.csv' skip 1 every 2::1 using 4:5 with lines lw 2 title 'A, 2c', \
  'paper_3a.csv' skip 1 every 2::1 using 4:5 with lines lw 2 title 'A, 3a', \
  'paper_3b.csv' skip 1 every 2::1 using 4:5 with lines lw 2 title 'A, 3b', \
  'paper_3c.csv' skip 1 every 2::1 using 4:5 with lines lw 2 title 'A, 3c'
reset
set datafile separator ','
set terminal pngcairo size 900,1000 font ',11'
set output 'fig7_errors_gas.png'
set multiplot layout 3,1 title 'Fig. 7: posture errors, GAS vs LAS 2c'
set grid
set key right
set lmargin 12
set rmargin 14
set xrange [0:*]
set ylabel 'x_e [m]'
unset xlabel
plot 'paper_2c.csv' skip 1 every 2::1 using 1:9 with lines lw 2 title '2c', \
  'paper_3a.csv' skip 1 every 2::1 using 1:9 with lines lw 2 title '3a', \
  'paper_3b.csv' skip 1 every 2::1 using 1:9 with lines lw 2 title '3b', \
  'paper_3c.csv' skip 1 every 2::1 using 1:9 with lines lw 2 title '3c'
set ylabel 'y_e [m]'
unset xlabel
plot 'paper_2c.csv' skip 1 every 2::1 using 1:10 with lines lw 2 title '2c', \
  'paper_3a.csv' skip 1 every 2::1 using 1:10 with lines lw 2 title '3a', \
  'paper_3b.csv' skip 1 every 2::1 using 1:10 with lines lw 2 title '3b', \
  'paper_3c.csv' skip 1 every 2::1 using 1:10 with lines lw 2 title '3c'
set ylabel '{/Symbol y}_e [rad]'
set xlabel 't [s]'
plot 'paper_2c.csv' skip 1 every 2::1 using 1:11 with lines lw 2 title '2c', \
  'paper_3a.csv' skip 1 every 2::1 using 1:11 with lines lw 2 title '3a', \
  'paper_3b.csv' skip 1 every 2::1 using 1:11 with lines lw 2 title '3b', \
  'paper_3c.csv' skip 1 every 2::1 using 1:11 with lines lw 2 title '3c'
unset multiplot
