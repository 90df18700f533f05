set terminal pngcairo size 960,600 font 'sans,10'
set logscale xy
set format y '%g'
set grid
set key outside right top
set xlabel 'time per frame (ms; GPU: llvmpipe; cpu: the fast CPU path)'
set ylabel 'RMS error against the 8-zone reference (%)'
set output 'error_vs_time_1024x512.png'
set title 'hdrshim: error against run time, 1024x512 (lines: Pareto fronts of the GPU and of the fast CPU path)'
plot 'error_vs_time_1024x512.dat' index 0 using 1:2 with points pt 7 lc 1 title 'city', 'error_vs_time_1024x512_fronts.dat' index 0 using 1:2 with lines lc 1 notitle, 'error_vs_time_1024x512.dat' index 1 using 1:2 with points pt 8 lc 2 title 'forest', 'error_vs_time_1024x512_fronts.dat' index 1 using 1:2 with lines lc 2 notitle, 'error_vs_time_1024x512.dat' index 2 using 1:2 with points pt 9 lc 3 title 'interior', 'error_vs_time_1024x512_fronts.dat' index 2 using 1:2 with lines lc 3 notitle, 'error_vs_time_1024x512.dat' index 3 using 1:2 with points pt 10 lc 4 title 'studio', 'error_vs_time_1024x512_fronts.dat' index 3 using 1:2 with lines lc 4 notitle, 'error_vs_time_1024x512.dat' index 4 using 1:2 with points pt 11 lc 5 title 'sunrise', 'error_vs_time_1024x512_fronts.dat' index 4 using 1:2 with lines lc 5 notitle
