experiment: {dataset: objects, robots: 2}
radio: {range_m: 5}
optimizer: {method: condensed}
