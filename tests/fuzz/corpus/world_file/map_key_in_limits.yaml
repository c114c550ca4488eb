limits: {[1]: 2}
robots: []
