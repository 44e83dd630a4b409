import csv,collections,sys
r=[]
for f in sys.argv[1:]: r+=list(csv.DictReader(open(f)))
m=collections.defaultdict(list); t=collections.defaultdict(lambda: collections.defaultdict(list))
for x in r:
    m[x['model']].append(int(x['success'])); t[x['model']][x['task']].append(int(x['success']))
tasks=list(t[r[0]['model']].keys())
for k,v in m.items(): print(k.split('/')[-1], len(v), round(100*sum(v)/len(v),1))
print(f"{'task':18s}",' '.join(f"{k.split('/')[-1][-8:]:>8s}" for k in m))
for tk in tasks: print(f"{tk:18s}",' '.join(f"{100*sum(t[k][tk])/max(1,len(t[k][tk])):8.1f}" for k in m))
