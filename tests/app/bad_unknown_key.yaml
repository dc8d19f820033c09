name: bad
load: {mass: 4}
uavs: {ring: {count: 4, radius: 0.5}}
cable: {model: rigid, lenght: 3}
