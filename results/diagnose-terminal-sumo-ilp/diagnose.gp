set terminal pngcairo size 1100,600 noenhanced
set output 'diagnose.png'
set datafile separator ','
set multiplot layout 2,1
set xlabel 't (s)'
set ylabel '|error| (carts)'
set key outside right
set title 'prediction error by kind, k = 1'
plot 'diagnose_time.csv' every ::1 using ($1 == 1 ? $3 : 1/0):4 with lines title 'rate', 'diagnose_time.csv' every ::1 using ($1 == 1 ? $3 : 1/0):5 with lines title 'capacity', 'diagnose_time.csv' every ::1 using ($1 == 1 ? $3 : 1/0):6 with lines title 'order', 'diagnose_time.csv' every ::1 using ($1 == 1 ? $3 : 1/0):7 with lines title 'travel time'
set title 'prediction error by kind, k = 16'
plot 'diagnose_time.csv' every ::1 using ($1 == 16 ? $3 : 1/0):4 with lines title 'rate', 'diagnose_time.csv' every ::1 using ($1 == 16 ? $3 : 1/0):5 with lines title 'capacity', 'diagnose_time.csv' every ::1 using ($1 == 16 ? $3 : 1/0):6 with lines title 'order', 'diagnose_time.csv' every ::1 using ($1 == 16 ? $3 : 1/0):7 with lines title 'travel time'
unset multiplot
